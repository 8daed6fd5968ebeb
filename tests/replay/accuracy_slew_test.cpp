// Reorientation like the paper's Figs. 6–8 on the daemon's feed rule, 5 seeds pooled: the
// paper's 20″ and 18 ″/s over the slew phase, for slews to 1.5 and 2 °/s, the time tag (lag) and
// the consistency of the stated 1σ (NEES).
#include "accuracy_common.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {
sim::ScenarioSpec slew(std::uint64_t seed, const char* motion) {
  sim::ScenarioSpec s;
  s.base_config.kind = "joint";  // the paper's estimator (accuracy_common.hpp)
  s.motion = motion;
  s.duration_s = 400;
  s.seed = seed;
  return s;
}
}  // namespace

TEST(Slew, ToOnePointFiveDegPerSecond) {
  LagPool lag;
  NeesPool nees;
  const auto nees_of = nees.collect("slew", 60);
  const auto p = pooled("slew 1.5 °/s, slew phase", [](std::uint64_t s) { return slew(s, "slew"); }, "slew", 60,
                        [&](const sim::ScenarioRun& r) {
                          lag.add(r);
                          nees_of(r);
                          // Fig. 7: M collapses to M0 at the slew's onset and climbs back to Mmax after it.
                          int min_during = 100, max_before = 0, final_m = 0;
                          for (const auto& pt : r.eval.series) {
                            if (pt.t_s > 100 && pt.t_s < 120) max_before = std::max(max_before, pt.window);
                            if (pt.t_s >= 120 && pt.t_s < 140) min_during = std::min(min_during, pt.window);
                            if (pt.t_s > 390) final_m = pt.window;
                          }
                          EXPECT_EQ(max_before, 20);
                          EXPECT_LE(min_during, 4);
                          EXPECT_EQ(final_m, 20);
                        });
  expect_within(p.attitude_arcsec, 20.0, "attitude (paper: 20″)");
  expect_within(p.rate_arcsec_s, 18.0, "rate (paper: 18 ″/s)");
  lag.expect_exact("joint slew 1.5 °/s");  // measured -0.27 ms
  nees.expect_consistent("joint slew 1.5 °/s, stated 1 sigma");  // measured 5.12 / 3.57
}

TEST(Slew, ToTwoDegPerSecond) {
  LagPool lag;
  NeesPool nees;
  const auto nees_of = nees.collect("slew", 60);
  const auto p = pooled("slew 2 °/s, slew phase", [](std::uint64_t s) { return slew(s, "slew2"); }, "slew", 60,
                        [&](const sim::ScenarioRun& r) {
                          lag.add(r);
                          nees_of(r);
                        });
  expect_within(p.attitude_arcsec, 20.0, "attitude (paper: 20″)");
  expect_within(p.rate_arcsec_s, 18.0, "rate (paper: 18 ″/s)");
  lag.expect_exact("joint slew 2 °/s");  // measured -0.26 ms
  nees.expect_consistent("joint slew 2 °/s, stated 1 sigma");  // measured 5.10 / 3.64
}
