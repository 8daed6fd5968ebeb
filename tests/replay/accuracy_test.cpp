// Accuracy of the joint filter on fixed seeds (deterministic), and recovery from bad input.
// Thresholds are issue 2's acceptance; the measured figures are in docs/results.md.
#include <gtest/gtest.h>

#include "sim/run.hpp"

using namespace orientd;

namespace {
sim::ScenarioRun run_scenario(const sim::ScenarioSpec& s) { return sim::run_scenario(s, 60.0); }
const sim::PhaseResult& phase(const sim::ScenarioRun& r, const char* name) { return sim::find_phase(r.eval, name); }
}  // namespace

namespace {

void print(const char* what, const sim::PhaseResult& p) {
  std::printf("%-28s att RMS %.2f %.2f %.2f ″  rate RMS %.2f %.2f %.2f ″/s  predict %.0f%%  M %.1f\n", what,
              p.attitude_arcsec.rms[0], p.attitude_arcsec.rms[1], p.attitude_arcsec.rms[2], p.rate_arcsec_s.rms[0],
              p.rate_arcsec_s.rms[1], p.rate_arcsec_s.rms[2],
              100.0 * static_cast<double>(p.source_counts[1]) / static_cast<double>(p.count ? p.count : 1), p.mean_window);
}

sim::ScenarioSpec orbital(std::uint64_t seed, double duration = 1800) {
  sim::ScenarioSpec s;
  s.motion = "orbital";
  s.duration_s = duration;
  s.seed = seed;
  return s;
}

}  // namespace

class Seeds : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(Seeds, Orbital30MinutesWithinPaper) {
  const auto r = run_scenario(orbital(GetParam()));
  const auto& all = phase(r, "all");
  print("orbital 30 min", all);
  EXPECT_TRUE(all.all_finite);
  EXPECT_EQ(r.eval.missing, 0u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(all.attitude_arcsec.rms[a], 2.5) << "axis " << a;
    EXPECT_LE(all.rate_arcsec_s.rms[a], 12.0) << "axis " << a;
  }
}

TEST_P(Seeds, SlewLikeFig6) {
  sim::ScenarioSpec s;
  s.motion = "slew";
  s.duration_s = 400;
  s.seed = GetParam();
  const auto r = run_scenario(s);
  const auto& slew = phase(r, "slew");
  print("slew 1.5 deg/s", slew);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(slew.attitude_arcsec.rms[a], 20.0) << "axis " << a;
    EXPECT_LE(slew.rate_arcsec_s.rms[a], 25.0) << "axis " << a;
  }
  // Fig. 7: M collapses to M0 at slew onset and climbs back to Mmax after it.
  const auto& series = r.eval.series;
  int min_during = 100, max_before = 0, final_m = 0;
  for (const auto& p : series) {
    if (p.t_s > 100 && p.t_s < 120) max_before = std::max(max_before, p.window);
    if (p.t_s >= 120 && p.t_s < 140) min_during = std::min(min_during, p.window);
    if (p.t_s > 390) final_m = p.window;
  }
  EXPECT_EQ(max_before, 20);
  EXPECT_EQ(min_during, 4);
  EXPECT_EQ(final_m, 20);
  sim::ScenarioSpec s2 = s;
  s2.motion = "slew2";
  print("slew 2 deg/s (reported)", phase(run_scenario(s2), "slew"));
}

INSTANTIATE_TEST_SUITE_P(ThreeSeeds, Seeds, ::testing::Values(1u, 2u, 3u));

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { nominal_ = new sim::ScenarioRun(run_scenario(orbital(4, 600))); }
  static void TearDownTestSuite() { delete nominal_; }
  static void expect_recovered(const sim::ScenarioRun& r, const sim::ScenarioRun& nominal, const char* phase_name,
                               const char* what) {
    const auto& p = phase(r, phase_name);
    const auto& n = phase(nominal, "all");
    print(what, p);
    ASSERT_GT(p.count, 100u);
    EXPECT_TRUE(phase(r, "all").all_finite);
    EXPECT_EQ(r.eval.non_finite, 0u);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(p.attitude_arcsec.rms[a], 2.0 * n.attitude_arcsec.rms[a]) << what << " axis " << a;
      EXPECT_LE(p.rate_arcsec_s.rms[a], 2.0 * n.rate_arcsec_s.rms[a]) << what << " axis " << a;
    }
  }
  static void expect_recovered(const sim::ScenarioRun& r, const char* phase_name, const char* what) {
    expect_recovered(r, *nominal_, phase_name, what);
  }
  static sim::ScenarioRun* nominal_;
};
sim::ScenarioRun* BadInput::nominal_ = nullptr;

TEST_F(BadInput, OutliersFlaggedValid) {
  // Several seeds: outlier handling was once marginal on one seed and fine on another.
  // Several seeds: outlier handling passed on one seed while it was marginal on others.
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    auto s = orbital(seed, 600);
    const auto nominal = seed == 4 ? *nominal_ : run_scenario(s);
    s.outlier_probability = 0.03;
    const auto r = run_scenario(s);
    EXPECT_GT(r.counters.tracker_outlier + r.counters.pairs_rejected, 10u);
    expect_recovered(r, nominal, "all", "outliers 3% flagged valid");
  }
}

TEST_F(BadInput, BothTrackersOut30Seconds) {
  auto s = orbital(4, 600);
  s.dropout_start_s = 200;
  s.dropout_length_s = 30;
  const auto r = run_scenario(s);
  EXPECT_GE(r.counters.tracker_flagged_invalid, 58u);
  EXPECT_GT(r.counters.window_restarts, 0u);
  print("during 30 s dropout", phase(r, "dropout"));
  expect_recovered(r, "recover", "30 s after a 30 s dropout");
}

TEST_F(BadInput, GyroOffsetStep) {
  auto s = orbital(4, 600);
  s.gyro_steps.push_back({200.0, 1, 100.0 * kRadPerArcsec});
  const auto r = run_scenario(s);
  EXPECT_GT(r.counters.offset_steps_detected, 0u);
  expect_recovered(r, "gyrostep", "30 s after a 100″/s offset step");
}

TEST_F(BadInput, OneTrackerDead) {
  auto s = orbital(4, 600);
  s.tracker2_dead_after_s = 200;
  const auto r = run_scenario(s);
  EXPECT_GT(r.counters.epochs_single1, 300u);
  const auto& p = phase(r, "dead2");
  const auto& n = phase(*nominal_, "all");
  print("tracker 2 dead (after 30 s)", p);
  EXPECT_EQ(r.eval.non_finite, 0u);
  // X and Y keep the fused accuracy (within 2×); about tracker 1's boresight a single tracker
  // has 20″ noise instead of 2″, so Z is held to the single-tracker bound (SPEC A.5).
  for (int a = 0; a < 2; ++a) EXPECT_LE(p.attitude_arcsec.rms[a], 2.0 * n.attitude_arcsec.rms[a]) << a;
  EXPECT_LE(p.attitude_arcsec.rms[2], 20.0);
  for (int a = 0; a < 3; ++a) EXPECT_LE(p.rate_arcsec_s.rms[a], 2.0 * n.rate_arcsec_s.rms[a]) << a;
  EXPECT_GT(p.source_counts[3], p.count / 2);  // reported as "single"
}
