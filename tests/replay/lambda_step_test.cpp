// Tracker 2's mount shifts in flight (a shock, a thermal snap): Λ steps. Λ's step test
// (pipeline/lambda_estimator.hpp) starts Λ again from the newest pairs, so both kinds are back
// to the accuracy of the same seeds without the shift 30 s after it, and no run without a step
// takes one. Without the step test (each case runs it switched off too, and must fail the
// bound there), a 52″ shift (30″ about each axis) leaves the joint kind at 147 / 142 / 164″ from
// 30 s after it (its pair gate refuses every pair from then on, so Λ never sees the new
// mounting) and the kalman kind at 7.2 / 5.3 / 9.1″ (its 30 min window takes the new pairs in
// slowly, tracker 2 refused by the filter meanwhile).
#include "accuracy_common.hpp"

#include "sim/run.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

constexpr double kShiftAt_s = 300.0;
const Vec3 kShift_arcsec(30.0, 30.0, 30.0);  // 52″ in all

sim::ScenarioSpec shifted(std::uint64_t seed, const char* kind, const Vec3& shift_arcsec, bool step_test = true) {
  auto s = orbital(seed, 900);
  s.base_config.kind = kind;
  s.tracker2_shift_at_s = kShiftAt_s;
  s.tracker2_shift_arcsec = shift_arcsec;
  if (!step_test) s.base_config.fusion.lambda_step_chi2 = 1e6;  // as before the step test
  return s;
}

void expect_follows_a_shift(const char* kind) {
  RmsPool after, reference, first30, without;
  for (const auto seed : kSeeds) {
    double step_at_s = -1.0;
    const auto run = sim::run_scenario(shifted(seed, kind, kShift_arcsec), 120.0, [&](const EstimatorOutput& o, const Estimator& e) {
      if (step_at_s < 0.0 && e.counters().lambda_steps > 0) step_at_s = (o.t - Timestamp{}).to_seconds();
    });
    const auto ref = sim::run_scenario(shifted(seed, kind, Vec3::Zero()), 120.0);
    const auto old = sim::run_scenario(shifted(seed, kind, kShift_arcsec, false), 120.0);
    EXPECT_EQ(run.counters.lambda_steps, 1u) << kind << " seed " << seed;
    std::printf("%s seed %llu  step taken %.1f s after the shift\n", kind, static_cast<unsigned long long>(seed), step_at_s - kShiftAt_s);
    EXPECT_GT(step_at_s, kShiftAt_s) << kind << " seed " << seed;
    EXPECT_LT(step_at_s, kShiftAt_s + 30.0) << kind << " seed " << seed;
    EXPECT_EQ(ref.counters.lambda_steps, 0u) << kind << " seed " << seed << " (no shift)";
    // Λ at the end against the new mounting: within what the pairs since the step allow (about
    // 20″/√600 about tracker 1's two weak axes) and the trackers' slow error.
    const Vec3 e = log_rotvec(run.data.true_lambda.conjugate() * run.lambda_end) * kArcsecPerRad;
    std::printf("%s seed %llu  Λ error at the end %6.2f %6.2f %6.2f ″\n", kind, static_cast<unsigned long long>(seed), e[0], e[1],
                e[2]);
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::fabs(e[a]), 5.0) << kind << " seed " << seed << " axis " << a;
    after.add(rms_of(sim::find_phase(run.eval, "shifted")));
    reference.add(rms_of(sim::find_phase(ref.eval, "shifted")));
    first30.add(rms_of(sim::find_phase(run.eval, "shift")));
    without.add(rms_of(sim::find_phase(old.eval, "shifted")));
    print_phase(std::string(kind) + " seed " + std::to_string(seed) + " shifted", sim::find_phase(run.eval, "shifted"));
  }
  const Vec3 a = after.rms(), r = reference.rms(), f = first30.rms(), w = without.rms();
  std::printf("%s: from 30 s after the shift %6.2f %6.2f %6.2f ″, without the shift %6.2f %6.2f %6.2f ″, without the step test "
              "%6.2f %6.2f %6.2f ″; the 30 s %6.2f %6.2f %6.2f ″\n",
              kind, a[0], a[1], a[2], r[0], r[1], r[2], w[0], w[1], w[2], f[0], f[1], f[2]);
  // The case needs the step test: without it some axis is beyond the bound below.
  EXPECT_GT((w - 1.3 * r).maxCoeff(), 0.0) << kind << ": the shift is followed without the step test too";
  for (int k = 0; k < 3; ++k) {
    // Nominal again: within 1.3× of the same seeds without the shift. Not closer: Λ's new window
    // learns tracker 1's two weak axes again at 20″/√N, as at start-up, and Z (the body axis
    // only tracker 2 sees well, through Λ) carries it (measured: Z 2.09 against 1.74″ for the
    // kalman kind, 2.18 against 1.86″ for the joint kind; X and Y within 0.05″).
    EXPECT_LE(a[k], 1.3 * r[k]) << kind << " axis " << k;
  }
  // The 30 s after the shift, before and while the step test sees it: bounded, not nominal
  // (measured: joint 15 / 24 / 26″, kalman 1.8 / 2.0 / 4.0″).
  for (int k = 0; k < 3; ++k) EXPECT_LE(f[k], 40.0) << kind << " axis " << k << " in the 30 s after the shift";
}

}  // namespace

TEST(LambdaStep, JointKindFollowsAMountShift) { expect_follows_a_shift("joint"); }

TEST(LambdaStep, KalmanKindFollowsAMountShift) { expect_follows_a_shift("kalman"); }

// The step test's false alarms: none on the scenarios nearest to one, trackers 0.5 s apart (the
// kalman kind's carried pairs share their results) and 3 % outliers flagged valid.
TEST(LambdaStep, NoStepWithoutOne) {
  for (const char* kind : {"joint", "kalman"}) {
    for (const auto seed : kSeeds) {
      auto offset = orbital(seed, 900);
      offset.base_config.kind = kind;
      offset.tracker2_offset_s = 0.5;
      EXPECT_EQ(sim::run_scenario(offset, 120.0).counters.lambda_steps, 0u) << kind << " seed " << seed << " trackers 0.5 s apart";
      auto outliers = orbital(seed, 600);
      outliers.base_config.kind = kind;
      outliers.outlier_probability = 0.03;
      EXPECT_EQ(sim::run_scenario(outliers, 120.0).counters.lambda_steps, 0u) << kind << " seed " << seed << " 3 % outliers";
    }
  }
}
