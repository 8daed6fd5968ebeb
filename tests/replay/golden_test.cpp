// The committed output of a short scenario; any numerical change shows as a failure here and as a
// reviewable diff after scripts/update-golden.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/replay/scenario_runner.hpp"

using namespace orientd;

sim::ScenarioSpec golden_spec() {
  sim::ScenarioSpec s;
  s.motion = "slew";
  s.slew_start_s = 30;
  s.duration_s = 120;
  s.seed = 11;
  s.outlier_probability = 0.02;
  return s;
}

TEST(Golden, ReplayTwiceIsByteIdentical) {
  const auto a = orientd::testing::run_scenario(golden_spec(), 0, true);
  const auto b = orientd::testing::run_scenario(golden_spec(), 0, true);
  EXPECT_EQ(a.csv, b.csv);
}

TEST(Golden, MatchesCommittedOutput) {
  const auto r = orientd::testing::run_scenario(golden_spec(), 0, true);
  const std::string path = std::string(ORIENTD_SOURCE_DIR) + "/tests/replay/golden/output.csv";
  if (const char* upd = std::getenv("ORIENTD_UPDATE_GOLDEN"); upd && std::string(upd) == "1") {
    std::ofstream(path) << r.csv;
    GTEST_SKIP() << "golden output rewritten: " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string golden = ss.str();
  if (golden != r.csv) {
    std::size_t line = 1, i = 0;
    for (; i < std::min(golden.size(), r.csv.size()) && golden[i] == r.csv[i]; ++i) line += golden[i] == '\n';
    FAIL() << "output differs from the golden file from line " << line << " (run scripts/update-golden and review the diff)";
  }
}
