// The trackers' slowly varying error (periods of minutes) larger than the configured
// tracker.slow_sigma (1″). Both kinds measure it from Λ's step-test medians
// (pipeline/lambda_estimator.hpp) and use the larger of the two. Before, with the simulated slow
// error at 3″: Λ's step test fired on it (2–4 false steps in 4 of 5 orbital runs), the joint kind's stated 1σ
// was too small (attitude NEES 9.7) and the kalman kind's quiet motion model grew to follow the
// trackers (orbital 3.61 / 4.01 / 4.62″ and 1.3–1.4 ″/s against the joint kind's
// 2.88 / 3.58 / 4.30″).
#include "accuracy_common.hpp"

#include <optional>

#include "sim/run.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

struct SlowRun {
  sim::ScenarioRun run;
  std::optional<double> measured_arcsec;  // at the end of the run
};

SlowRun run_slow(std::uint64_t seed, const char* kind, double lf_arcsec) {
  std::optional<double> measured;
  auto run = sim::run_scenario(orbital_slow_error(seed, kind, lf_arcsec), 120.0, [&](const EstimatorOutput&, const Estimator& e) {
    measured = e.measured_slow_sigma_rad();
  });
  if (measured) *measured *= kArcsecPerRad;
  return {std::move(run), measured};
}

// The measurement, per seed, after 30 min: within ±35 % of the simulated slow error's nominal
// 1σ. Each seed draws three sinusoids of 60–600 s per tracker axis, so what a run realises
// differs from the nominal, and Λ's 30 min window takes in part of the slowest (measured:
// 0.72–1.09″ at 1″, 2.28–3.22″ at 3″, seed 3 lowest at both).
void expect_measured(const SlowRun& r, const char* kind, double lf_arcsec, std::uint64_t seed) {
  ASSERT_TRUE(r.measured_arcsec.has_value()) << kind << " seed " << seed;
  std::printf("%s seed %llu  slow error %.1f″  measured %.2f″\n", kind, static_cast<unsigned long long>(seed), lf_arcsec,
              *r.measured_arcsec);
  EXPECT_GE(*r.measured_arcsec, 0.65 * lf_arcsec) << kind << " seed " << seed;
  EXPECT_LE(*r.measured_arcsec, 1.35 * lf_arcsec) << kind << " seed " << seed;
}

}  // namespace

TEST(TrackerSlowError, MeasuredAsConfigured) {
  for (const auto seed : kSeeds) expect_measured(run_slow(seed, "joint", 1.0), "joint", 1.0, seed);
}

// Three times the configured slow error: no false Λ steps, each kind's stated 1σ consistent,
// and the kalman kind's attitude within 1.1× of the joint kind's on every axis, its rate at the
// issue's 1 ″/s (measured: joint 2.42 / 3.57 / 3.66″, kalman 2.56 / 3.65 / 3.69″ and
// 0.58 / 0.58 / 0.71 ″/s; NEES 2.4 and 2.7).
TEST(TrackerSlowError, ThreeTimesTheConfigured) {
  constexpr double kLf = 3.0;
  RmsPool attitude_joint, attitude_kalman, rate_kalman;
  NeesPool nees_joint, nees_kalman;
  const auto collect_joint = nees_joint.collect("all", 120.0);
  const auto collect_kalman = nees_kalman.collect("all", 120.0);
  for (const auto seed : kSeeds) {
    for (const char* kind : {"joint", "kalman"}) {
      const SlowRun r = run_slow(seed, kind, kLf);
      const bool joint = std::string(kind) == "joint";
      expect_measured(r, kind, kLf, seed);
      EXPECT_EQ(r.run.counters.lambda_steps, 0u) << kind << " seed " << seed;
      const auto& phase = sim::find_phase(r.run.eval, "all");
      ASSERT_GT(phase.count, 10000u) << kind << " seed " << seed;
      print_phase(std::string(kind) + " seed " + std::to_string(seed), phase);
      (joint ? attitude_joint : attitude_kalman).add(rms_of(phase));
      if (!joint) rate_kalman.add(Vec3(phase.rate_arcsec_s.rms[0], phase.rate_arcsec_s.rms[1], phase.rate_arcsec_s.rms[2]));
      (joint ? collect_joint : collect_kalman)(r.run);
    }
  }
  const Vec3 j = attitude_joint.rms(), k = attitude_kalman.rms(), w = rate_kalman.rms();
  std::printf("slow error 3″: joint %6.2f %6.2f %6.2f ″, kalman %6.2f %6.2f %6.2f ″ and %5.2f %5.2f %5.2f ″/s\n", j[0], j[1], j[2],
              k[0], k[1], k[2], w[0], w[1], w[2]);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(k[a], 1.1 * j[a]) << "axis " << a;
    EXPECT_LE(w[a], 1.0) << "axis " << a;
  }
  nees_joint.expect_consistent("joint, slow error 3″");
  nees_kalman.expect_consistent("kalman, slow error 3″");
}
