// The committed output of a short scenario; any numerical change shows as a failure here and as a
// reviewable diff after scripts/update-golden.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sim/run.hpp"

using namespace orientd;

sim::ScenarioSpec golden_spec() {
  sim::ScenarioSpec s;
  s.base_config.kind = "joint";  // the golden outputs are the paper's estimator's
  s.motion = "slew";
  s.slew_start_s = 30;
  s.duration_s = 120;
  s.seed = 11;
  s.outlier_probability = 0.02;
  return s;
}

// Field by field: numbers within `tol`, everything else identical, the same rows and columns.
[[maybe_unused]] static bool csv_fields_match(const std::string& a, const std::string& b, double tol) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(ia, la)), gb = static_cast<bool>(std::getline(ib, lb));
    if (ga != gb) return false;
    if (!ga) return true;
    std::istringstream fa(la), fb(lb);
    std::string xa, xb;
    while (true) {
      const bool ha = static_cast<bool>(std::getline(fa, xa, ',')), hb = static_cast<bool>(std::getline(fb, xb, ','));
      if (ha != hb) return false;
      if (!ha) break;
      if (xa == xb) continue;
      char *ea = nullptr, *eb = nullptr;
      const double va = std::strtod(xa.c_str(), &ea), vb = std::strtod(xb.c_str(), &eb);
      if (*ea != '\0' || *eb != '\0' || std::fabs(va - vb) > tol) return false;
    }
  }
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
  if (golden == csv) return;
  std::size_t line = 1, i = 0;
  for (; i < std::min(golden.size(), csv.size()) && golden[i] == csv[i]; ++i) line += golden[i] == '\n';
#if defined(__x86_64__)
  FAIL() << "output differs from the golden file from line " << line << " (run scripts/update-golden and review the diff)";
#else
  // The file is x86-64's output. Another architecture's libm (or Eigen's SIMD order) may round a
  // few results differently in the last bit: measured on arm64 (qemu-aarch64, Debian 12), 5 of
  // 1202 rows differ, each by at most 1e-15 in one quaternion component (4e-10 arcsec), rates,
  // 1 sigma columns, sources, windows and flags identical. Every text field must then match
  // exactly and every number to 1e-12.
  EXPECT_TRUE(csv_fields_match(golden, csv, 1e-12)) << "output differs from the golden file beyond 1e-12 from line " << line;
#endif
}
