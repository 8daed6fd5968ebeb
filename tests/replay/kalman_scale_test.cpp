// The kalman kind's rate-sensor scale factors in quiet flight. There a scale error s_i shows only
// as s_i·a_iᵀω with ω the orbital rate (0.07 °/s), which the offset b_i explains as well; the
// filter used to move s_i anyway, on the innovations' slight biases from a tracker error it does
// not model (a slowly varying error 3× the configured 1″: by up to 0.3–8.7 % in 30 min over the
// five seeds, while its own 1σ stayed at the prior's 0.5 %). The calibration it exports (and a
// restart restores) then carried that error into the next slew: 9.13 / 9.88 / 26.61″ against
// 6.60 / 8.10 / 11.93″ with the ground scale factors. Below calibration.scale_min_rate on a
// sensor's axis the filter now holds s_i as a consider state (pipeline/kalman_filter.hpp).
#include "accuracy_common.hpp"

#include "sim/run.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

constexpr double kSlowErrorArcsec = 3.0;  // 3× the configured tracker.slow_sigma

sim::ScenarioSpec quiet(std::uint64_t seed) { return orbital_slow_error(seed, "kalman", kSlowErrorArcsec); }

// A 300 s slew to 1.5 °/s from 120 s, with the trackers' slow error `lf_arcsec`.
sim::ScenarioSpec slew(std::uint64_t seed, double lf_arcsec) {
  sim::ScenarioSpec s;
  s.base_config.kind = "kalman";
  s.motion = "slew";
  s.duration_s = 300;
  s.seed = seed;
  s.tracker_lf_sigma_arcsec = lf_arcsec;
  return s;
}

// The quiet runs, once for the tests that use them.
const std::vector<sim::ScenarioRun>& quiet_runs() {
  static const std::vector<sim::ScenarioRun> runs = [] {
    std::vector<sim::ScenarioRun> v;
    for (const auto seed : kSeeds) v.push_back(sim::run_scenario(quiet(seed), 120.0));
    return v;
  }();
  return runs;
}

// The largest |k / k_ground − 1| over the three sensors at the end of a run.
double scale_moved(const sim::ScenarioRun& r) {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    worst = std::max(worst, std::fabs(r.calibration_end.params.scale_per_rad_s[i] / r.data.config.gyro.sensors[i].scale_per_rad_s - 1.0));
  return worst;
}

}  // namespace

TEST(KalmanScale, HeldInQuietFlight) {
  for (std::size_t n = 0; n < kSeeds.size(); ++n) {
    const auto seed = kSeeds[n];
    const auto& run = quiet_runs()[n];
    const double moved = scale_moved(run);
    std::printf("seed %llu  scale moved from the ground value by up to %.5f\n", static_cast<unsigned long long>(seed), moved);
    // Held exactly (the orbital rate is far below scale_min_rate on every axis).
    EXPECT_EQ(moved, 0.0) << "seed " << seed;
    // ... and reported so: no block estimated a scale factor (status, housekeeping, state file).
    for (int i = 0; i < 3; ++i) EXPECT_EQ(run.calibration_end.scale_updates[i], 0u) << "seed " << seed << " sensor " << i;
    print_phase("seed " + std::to_string(seed), sim::find_phase(run.eval, "all"));
  }
}

// In a slew the rate on each sensor's axis is far above scale_min_rate, and the scale factors are
// learnt there as before: the calibration's end error is smaller than the ground value's.
TEST(KalmanScale, LearntInASlew) {
  double ground2 = 0.0, end2 = 0.0;
  for (const auto seed : kSeeds) {
    const auto run = sim::run_scenario(slew(seed, sim::ScenarioSpec{}.tracker_lf_sigma_arcsec), 0.0);
    std::printf("seed %llu  blocks that estimated each scale factor: %u %u %u\n", static_cast<unsigned long long>(seed),
                run.calibration_end.scale_updates[0], run.calibration_end.scale_updates[1], run.calibration_end.scale_updates[2]);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(run.calibration_end.scale_updates[i], 0u) << "seed " << seed << " sensor " << i;
      const double k_true = run.data.true_scale_per_rad_s[i];
      const double g = run.data.config.gyro.sensors[i].scale_per_rad_s / k_true - 1.0;
      const double e = run.calibration_end.params.scale_per_rad_s[i] / k_true - 1.0;
      ground2 += g * g;
      end2 += e * e;
    }
  }
  const double ground = std::sqrt(ground2 / (3.0 * kSeeds.size())), end = std::sqrt(end2 / (3.0 * kSeeds.size()));
  std::printf("scale error RMS: ground %.5f, after the slew %.5f\n", ground, end);
  EXPECT_LT(end, 0.5 * ground);
}

// What the drift cost: the state a quiet run ends with, restored (as the daemon's state file is)
// into a slew. Against the same state with the scale factors at their ground values, the slew
// must be as good (before the consider states: 9.13 / 9.88 / 26.61″ against 6.60 / 8.10 /
// 11.93″, seeds 1 and 5 at 40.6 and 36.5″ about Z).
TEST(KalmanScale, RestoredIntoASlew) {
  RmsPool restored, reference;
  for (std::size_t n = 0; n < kSeeds.size(); ++n) {
    const auto seed = kSeeds[n];
    const auto& q = quiet_runs()[n];
    auto s = slew(seed, kSlowErrorArcsec);
    s.restored = PersistentState{q.calibration_end, q.lambda_end};
    const auto with_drift = sim::run_scenario(s, 0.0);
    for (int i = 0; i < 3; ++i) s.restored->calibration.params.scale_per_rad_s[i] = q.data.config.gyro.sensors[i].scale_per_rad_s;
    const auto ground_scale = sim::run_scenario(s, 0.0);
    restored.add(rms_of(sim::find_phase(with_drift.eval, "slew")));
    reference.add(rms_of(sim::find_phase(ground_scale.eval, "slew")));
    print_phase("seed " + std::to_string(seed) + " restored", sim::find_phase(with_drift.eval, "slew"));
    print_phase("seed " + std::to_string(seed) + " ground k", sim::find_phase(ground_scale.eval, "slew"));
  }
  const Vec3 a = restored.rms(), r = reference.rms();
  std::printf("slew after the quiet run's state: %6.2f %6.2f %6.2f ″, with the ground k: %6.2f %6.2f %6.2f ″\n", a[0], a[1], a[2], r[0],
              r[1], r[2]);
  for (int k = 0; k < 3; ++k) EXPECT_LE(a[k], 1.1 * r[k]) << "axis " << k;
}
