// The committed output of a short scenario; any numerical change shows as a failure here and as a
// reviewable diff after scripts/update-golden.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/run.hpp"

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
  const auto a = sim::output_csv(sim::run_scenario(golden_spec(), 0).outputs);
  const auto b = sim::output_csv(sim::run_scenario(golden_spec(), 0).outputs);
  EXPECT_EQ(a, b);
}

TEST(Golden, MatchesCommittedOutput) {
  const std::string csv = sim::output_csv(sim::run_scenario(golden_spec(), 0).outputs);
  const std::string path = std::string(ORIENTD_SOURCE_DIR) + "/tests/replay/golden/output.csv";
  if (const char* upd = std::getenv("ORIENTD_UPDATE_GOLDEN"); upd && std::string(upd) == "1") {
    std::ofstream(path) << csv;
    GTEST_SKIP() << "golden output rewritten: " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string golden = ss.str();
  if (golden != csv) {
    std::size_t line = 1, i = 0;
    for (; i < std::min(golden.size(), csv.size()) && golden[i] == csv[i]; ++i) line += golden[i] == '\n';
    FAIL() << "output differs from the golden file from line " << line << " (run scripts/update-golden and review the diff)";
  }
}
