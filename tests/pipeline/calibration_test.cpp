#include "pipeline/calibration.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "sim/rng.hpp"

using namespace orientd;

namespace {
// Synthetic epochs for a rotation at rate(t) about `axis`, with raw signals from true k and b.
struct Synth {
  GyroConfig gyro;
  RateSensorTriad triad{gyro};
  std::array<double, 3> k_true{}, b_true{};
  std::array<double, 3> usum{};
  std::uint64_t count = 0;
  double angle = 0, t = 0;
  Duration gap_time{}, gap_per_step{};  // time in gaps (lost samples, which the history interpolates)
  Vec3 axis = Vec3(1, 1, 1).normalized();
  sim::Rng rng{9};
  Synth() {
    for (int i = 0; i < 3; ++i) {
      k_true[i] = gyro.sensors[i].scale_per_rad_s * 1.01;
      b_true[i] = gyro.sensors[i].offset + gyro.sensors[i].scale_per_rad_s * 40 * kRadPerArcsec;
    }
  }
  // Advance one second at mean rate w (rad/s) and return the epoch at its end.
  CalibrationEpoch step(double w) {
    for (int s = 0; s < 700; ++s) {
      for (int i = 0; i < 3; ++i) usum[i] += k_true[i] * (triad.axis(i).dot(axis) * w + 10 * kRadPerArcsec * rng.normal()) + b_true[i];
      ++count;
    }
    angle += w;
    t += 1.0;
    gap_time += gap_per_step;
    return CalibrationEpoch{Timestamp::from_ns(std::llround(t * 1e9)), exp_rotvec(axis * angle), usum, count, gap_time};
  }
};
}  // namespace

TEST(Calibration, OffsetConvergesAtLowSteadyRate) {
  Synth s;
  CalibrationConfig cfg;
  Calibration c(cfg, s.triad);
  EstimatorCounters n;
  for (int i = 0; i < 200; ++i) c.add_epoch(s.step(1.0 * kRadPerArcsec * 60), n);  // 1 ′/s
  for (int i = 0; i < 3; ++i) {
    const double err_arcsec_s = (c.params().offset[i] - s.b_true[i]) / s.k_true[i] * kArcsecPerRad;
    EXPECT_LT(std::fabs(err_arcsec_s), 2.0) << i;
  }
  EXPECT_GT(n.offset_estimates, 20u);
  EXPECT_TRUE(c.offset_calibrated());
  EXPECT_FALSE(c.scale_calibrated());
}

// Samples lost at random (1 % of them: 2 % of the time in gaps, which the history fills by
// interpolation) leave every interval usable; one mostly in a gap is not.
TEST(Calibration, IntervalsWithScatteredLostSamplesAreUsedLongGapsAreNot) {
  for (const auto& [gap_ms, usable] : {std::pair{20, true}, std::pair{150, false}}) {
    Synth s;
    s.gap_per_step = Duration::from_ms(gap_ms);
    CalibrationConfig cfg;
    Calibration c(cfg, s.triad);
    EstimatorCounters n;
    for (int i = 0; i < 200; ++i) c.add_epoch(s.step(1.0 * kRadPerArcsec * 60), n);
    EXPECT_EQ(c.offset_calibrated(), usable) << gap_ms << " ms of gaps a second";
    if (usable) {
      for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs((c.params().offset[i] - s.b_true[i]) / s.k_true[i] * kArcsecPerRad), 2.0) << i;
    } else {
      EXPECT_EQ(n.offset_estimates, 0u);
    }
  }
}

TEST(Calibration, ScaleConvergesDuringFastRotationWithKnownOffset) {
  Synth s;
  for (int i = 0; i < 3; ++i) s.b_true[i] = s.gyro.sensors[i].offset;
  CalibrationConfig cfg;
  Calibration c(cfg, s.triad);
  EstimatorCounters n;
  for (int i = 0; i < 120; ++i) c.add_epoch(s.step(2.0 * kRadPerDeg), n);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.params().scale_per_rad_s[i] / s.k_true[i], 1.0, 5e-4) << i;
  EXPECT_TRUE(c.scale_calibrated());
}

TEST(Calibration, OutlierRejectedAndStateRoundTrips) {
  Synth s;
  CalibrationConfig cfg;
  Calibration c(cfg, s.triad);
  EstimatorCounters n;
  for (int i = 0; i < 100; ++i) c.add_epoch(s.step(0.0), n);
  const auto before = c.state();
  // A 6-s transient of 400″/s on every sensor gives wild offset estimates: rejected, not averaged.
  const auto b_saved = s.b_true;
  for (int i = 0; i < 3; ++i) s.b_true[i] += s.k_true[i] * 400 * kRadPerArcsec;
  for (int i = 0; i < 6; ++i) c.add_epoch(s.step(0.0), n);
  s.b_true = b_saved;
  for (int i = 0; i < 12; ++i) c.add_epoch(s.step(0.0), n);
  EXPECT_GT(n.offset_rejected, 0u);
  EXPECT_EQ(n.offset_steps_detected, 0u);
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::fabs(c.params().offset[i] - before.params.offset[i]) / s.k_true[i] * kArcsecPerRad, 5.0);
  Calibration d(cfg, s.triad);
  ASSERT_TRUE(d.import_state(c.state()));
  EXPECT_EQ(d.params().offset, c.params().offset);
  // A corrupt state (zero or non-finite scale, NaN offset) is refused and changes nothing.
  for (double bad_k : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CalibrationState bad = c.state();
    bad.params.scale_per_rad_s[1] = bad_k;
    EXPECT_FALSE(d.import_state(bad)) << bad_k;
  }
  CalibrationState bad = c.state();
  bad.params.offset[2] = std::nan("");
  EXPECT_FALSE(d.import_state(bad));
  EXPECT_EQ(d.params().offset, c.params().offset);
}
