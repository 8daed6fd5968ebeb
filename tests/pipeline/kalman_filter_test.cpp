// The kalman kind's filter and estimator on noise-free, hand-made inputs: exact kinematics,
// the gate, offsets and scale factors found from trackers, late and early tracker results, and
// the exact time tag (the rest, on the simulator's data, is in tests/replay/accuracy_kalman_test).
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/joint_estimator.hpp"
#include "pipeline/kalman_estimator.hpp"
#include "pipeline/kalman_filter.hpp"

using namespace orientd;

namespace {

Timestamp sec(double s) { return Timestamp::from_ns(std::llround(s * 1e9)); }
const Quat kQ0 = exp_rotvec(Vec3(0.3, -1.0, 2.0));

KfVec sigma0() {
  KfVec s = KfVec::Zero();
  s.head<18>() << Vec3::Constant(20 * kRadPerArcsec), Vec3::Constant(0.1 * kRadPerDeg), Vec3::Constant(0.01 * kRadPerDeg),
      Vec3::Constant(60 * kRadPerArcsec), Vec3::Constant(8 * kRadPerArcsec), Vec3::Constant(0.005);
  return s;
}

// A spacecraft turning at a constant body rate; rate sensors with an offset and a scale error,
// no noise; trackers exact, at 1 Hz, delivered `delay` later.
// From accel_start_s on, the rate grows by accel_rad_s2 about its own axis (a manoeuvre's onset).
struct World {
  Vec3 w_rad_s = Vec3(0.02, -0.05, 0.3) * kRadPerDeg;
  Vec3 offset_rad_s = Vec3(40, -25, 10) * kRadPerArcsec;
  Vec3 scale_err = Vec3(0.002, -0.003, 0.001);
  double accel_start_s = 1e9, accel_rad_s2 = 0.0;
  Vec3 rate_at(double t) const {
    return w_rad_s + w_rad_s.normalized() * accel_rad_s2 * std::max(0.0, t - accel_start_s);
  }
  Quat q_at(double t) const {
    const double d = std::max(0.0, t - accel_start_s);
    return kQ0 * exp_rotvec(w_rad_s.normalized() * (w_rad_s.norm() * t + 0.5 * accel_rad_s2 * d * d));
  }
};

void feed(Estimator& e, const World& w, const EstimatorConfig& cfg, double t0, double t1, double delay, double period = 0.1) {
  // 700 Hz samples, tracker 1 and 2 results every second, outputs every `period`.
  const auto ground = cfg.gyro.sensors;
  const double dt = 1.0 / 700.0;
  double next_out = std::ceil(t0 / period) * period + 0.002;
  const auto k0 = static_cast<int>(std::ceil(t0 / dt));
  for (int k = k0; k * dt < t1; ++k) {
    const double t = k * dt;
    GyroSample g;
    g.t = sec(t);
    for (int i = 0; i < 3; ++i) {
      const double w_i = (1.0 + w.scale_err[i]) * ground[i].axis_ref.dot(w.rate_at(t)) + w.offset_rad_s[i];
      g.u[i] = ground[i].offset + ground[i].scale_per_rad_s * w_i;
    }
    e.on_gyro(g);
    const double te = std::floor(t) - delay;
    if (te >= 0 && std::floor(t) > std::floor(t - dt)) {
      for (int id = 1; id <= 2; ++id) {
        TrackerSample s;
        s.tracker = id;
        s.t_exposure = sec(te);
        s.t_arrival = sec(t);
        s.valid = true;
        const Quat q_st = id == 1 ? w.q_at(te) : (w.q_at(te) * cfg.fusion.lambda_ground.conjugate()).normalized();
        s.q_inertial_from_st = q_st;
        e.on_tracker(s);
      }
    }
    if (t >= next_out) {
      (void)e.output_at(sec(next_out));
      next_out += period;
    }
  }
}

EstimatorConfig kalman_config() {
  EstimatorConfig cfg;
  cfg.kind = "kalman";
  cfg.fusion.lambda_ground = exp_rotvec(Vec3(0, kPi / 2, 0));  // boresights 90° apart
  return cfg;
}

}  // namespace

TEST(KalmanFilter, PredictIsExactForConstantRate) {
  KalmanFilter f;
  f.reset(kQ0, sigma0());
  // Noise-free propagation of the mean over 10 s in 50 ms steps against the closed form
  // q ⊗ exp(ω t) (α = 0).
  KalmanProcessNoise n;
  const Vec3 w(0.01, 0.02, -0.03);
  // One gyro update gives ω most of the innovation (the offsets' prior is far tighter).
  const auto in = f.update_gyro(w, 0.0, Vec3::Constant(1e-20));
  EXPECT_GT(in.nis, 0.0);
  EXPECT_LT((f.omega() - w).norm(), 0.1 * w.norm());
  EXPECT_EQ(f.alpha().norm(), 0.0);
  for (int k = 0; k < 200; ++k) f.predict(0.05, n);
  EXPECT_LT(angle_between(f.q(), kQ0 * exp_rotvec(f.omega() * 10.0)) * kArcsecPerRad, 1e-6);
  // The covariance stays symmetric and positive.
  EXPECT_LT((f.P() - f.P().transpose()).norm(), 1e-18);
  EXPECT_GT(f.P().diagonal().head<18>().minCoeff(), 0.0);  // no residual model here: its states stay at zero
}

TEST(KalmanFilter, GateRefusesAFarTrackerAndLeavesTheStateAlone) {
  KalmanFilter f;
  f.reset(kQ0, sigma0());
  const Mat3 r = Vec3(2, 2, 20).cwiseProduct(Vec3(2, 2, 20)).asDiagonal() * (kRadPerArcsec * kRadPerArcsec);
  double nis = 0;
  // 5″ away: accepted, the attitude moves towards it.
  const Quat near = kQ0 * exp_rotvec(Vec3(5, 0, 0) * kRadPerArcsec);
  EXPECT_TRUE(f.update_tracker(near, quat_identity(), r, 16.27, &nis));
  EXPECT_LT(angle_between(f.q(), near), angle_between(kQ0, near));
  // 0.1° away: refused, nothing changed.
  const Quat before = f.q();
  const KfMat p_before = f.P();
  const Quat far = kQ0 * exp_rotvec(Vec3(0, 0.1 * kRadPerDeg, 0));
  EXPECT_FALSE(f.update_tracker(far, quat_identity(), r, 16.27, &nis));
  EXPECT_GT(nis, 16.27);
  EXPECT_EQ(angle_between(f.q(), before), 0.0);
  EXPECT_EQ((f.P() - p_before).norm(), 0.0);
}

// Below set_scale_min_rate on a sensor's axis its scale factor is a consider state: an update
// leaves its value and its own variance exactly as they were (gyro and tracker updates alike),
// while its covariance with the rest still changes; above that rate it is estimated.
TEST(KalmanFilter, ScaleFactorsBelowTheRateAreHeld) {
  const Mat3 r = Vec3(2, 2, 20).cwiseProduct(Vec3(2, 2, 20)).asDiagonal() * (kRadPerArcsec * kRadPerArcsec);
  const int s0 = KalmanFilter::kScale;
  for (const double rate_deg_s : {0.05, 1.0}) {
    KalmanFilter f;
    f.set_scale_min_rate(0.2 * kRadPerDeg);
    f.reset(kQ0, sigma0());
    // ω about sensor 1's axis only (the default axes are the reference axes).
    const Vec3 w(rate_deg_s * kRadPerDeg, 0.0, 0.0);
    f.update_gyro(w, 0.0, Vec3::Constant(1e-12));
    const bool held = rate_deg_s < 0.2;
    EXPECT_EQ(f.scale_considered()[0], held) << rate_deg_s;
    EXPECT_TRUE(f.scale_considered()[1] && f.scale_considered()[2]) << rate_deg_s;  // no rate on their axes
    const Vec3 s_before = f.scale();
    const Mat3 pss_before = f.P().block<3, 3>(s0, s0);
    const double cross_before = f.P()(KalmanFilter::kBias, s0);
    // A gyro block 20 ″/s off the prediction on every sensor, then a tracker 5″ off.
    f.update_gyro(f.omega() + Vec3::Constant(20 * kRadPerArcsec), 0.0, Vec3::Constant(1e-12));
    EXPECT_TRUE(f.update_tracker(f.q() * exp_rotvec(Vec3(5, -3, 4) * kRadPerArcsec), quat_identity(), r, 1e6, nullptr));
    for (int i = 1; i < 3; ++i) {
      EXPECT_EQ(f.scale()[i], s_before[i]) << rate_deg_s << " sensor " << i;
      EXPECT_EQ(f.P()(s0 + i, s0 + i), pss_before(i, i)) << rate_deg_s << " sensor " << i;
    }
    if (held) {
      EXPECT_EQ(f.scale()[0], s_before[0]);
      EXPECT_EQ(f.P()(s0, s0), pss_before(0, 0));
      EXPECT_NE(f.P()(KalmanFilter::kBias, s0), cross_before);  // its covariance with the offset still moves
    } else {
      EXPECT_NE(f.scale()[0], s_before[0]);
      EXPECT_LT(f.P()(s0, s0), pss_before(0, 0));
    }
    // Still a covariance: symmetric, positive on the diagonal.
    EXPECT_LT((f.P() - f.P().transpose()).norm(), 1e-18);
    EXPECT_GT(f.P().diagonal().head<18>().minCoeff(), 0.0);
  }
}

TEST(KalmanEstimator, FindsOffsetsAndFollowsTheMotionExactly) {
  const auto cfg = kalman_config();
  KalmanEstimator e(cfg);
  World w;
  feed(e, w, cfg, 0.0, 200.0, 1.0);
  // Noise-free: the output at t_j is the truth at t_j within a small fraction of an arcsecond
  // (the time tag is exact), and the rate sensors' offsets are found.
  const auto out = e.output_at(sec(200.002));
  EXPECT_EQ(out.source, OutputSource::kPredict);
  EXPECT_LT(angle_between(out.q_inertial_from_body, w.q_at(200.002)) * kArcsecPerRad, 0.2);
  EXPECT_LT((out.omega_body_rad_s - w.w_rad_s).norm() * kArcsecPerRad, 0.2);
  const auto cal = e.calibration();
  for (int i = 0; i < 3; ++i) {
    const auto& s = cfg.gyro.sensors[i];
    const double b_rad_s = (cal.params.offset[i] - s.offset) / s.scale_per_rad_s;
    // The offset as the filter sees it: scale error × rate along the axis is carried by s or b.
    const double seen = w.offset_rad_s[i] + w.scale_err[i] * s.axis_ref.dot(w.w_rad_s);
    const double from_scale = (cal.params.scale_per_rad_s[i] / s.scale_per_rad_s - 1.0) * s.axis_ref.dot(w.w_rad_s);
    EXPECT_NEAR((b_rad_s + from_scale) * kArcsecPerRad, seen * kArcsecPerRad, 0.5) << "sensor " << i;
  }
  EXPECT_EQ(e.counters().kalman_tracker_late, 0u);
  EXPECT_GT(e.counters().kalman_tracker_updates, 350u);
  EXPECT_GT(out.sigma_attitude_rad.maxCoeff(), 0.0);
}

// A manoeuvre's first half second, before the detector fires: the stated rate 1σ takes the
// newest rate-sensor innovations' departure, so the error stays within 3σ; before the onset the
// stated 1σ is the quiet filter's (a fraction of an arcsecond per second).
TEST(KalmanEstimator, StatedRateSigmaCoversAManoeuvresOnset) {
  const auto cfg = kalman_config();
  KalmanEstimator e(cfg);
  World w;
  w.accel_start_s = 100.0;
  w.accel_rad_s2 = 0.1 * kRadPerDeg;
  feed(e, w, cfg, 0.0, 99.95, 1.0);
  const auto before = e.output_at(sec(99.902));
  EXPECT_LT(before.sigma_rate_rad_s.maxCoeff() * kArcsecPerRad, 3.0);
  // 0.5 s in: 180 ″/s of change, not yet enough for the detector (1 s of innovations, χ² 40).
  feed(e, w, cfg, 99.95, 100.5, 1.0);
  const auto onset = e.output_at(sec(100.502));
  EXPECT_EQ(e.counters().kalman_manoeuvre_starts, 0u);
  const Vec3 err = onset.omega_body_rad_s - w.rate_at(100.502);
  EXPECT_GT(err.norm() * kArcsecPerRad, 30.0) << "the onset should have taken the quiet model by surprise";
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::fabs(err[a]), 3.0 * onset.sigma_rate_rad_s[a]) << "axis " << a << ": error " << err[a] * kArcsecPerRad
                                                                  << " ″/s, stated 1σ " << onset.sigma_rate_rad_s[a] * kArcsecPerRad;
}

TEST(KalmanEstimator, ResultsBehindTheHorizonAreCountedLate) {
  auto cfg = kalman_config();
  cfg.limits.max_tracker_age = Duration::from_s(3);
  cfg.kalman.horizon = Duration::from_ms(1250);
  KalmanEstimator e(cfg);
  World w;
  feed(e, w, cfg, 0.0, 30.0, 2.0);  // results 2 s late: behind a 1.25 s horizon
  EXPECT_GT(e.counters().kalman_tracker_late, 50u);
  // The first pair was waiting before the horizon existed: one started the filter, its partner at
  // the same exposure was applied; no result after them was used.
  EXPECT_EQ(e.counters().kalman_resets, 1u);
  EXPECT_EQ(e.counters().kalman_tracker_updates, 1u);
}

TEST(KalmanEstimator, RateSensorsStoppedIsDegradedNotAGyroOutput) {
  const auto cfg = kalman_config();
  KalmanEstimator e(cfg);
  World w;
  feed(e, w, cfg, 0.0, 60.0, 1.0);
  // No more samples: the outputs say so (degraded), trackers still carry them.
  const auto out = e.output_at(sec(60.5));
  EXPECT_TRUE(out.flags & kFlagGyroDegraded);
  EXPECT_NE(out.source, OutputSource::kGyro);
  EXPECT_LT(angle_between(out.q_inertial_from_body, w.q_at(60.5)) * kArcsecPerRad, 1.0);
}

TEST(KalmanEstimator, ImportedCalibrationIsReportedAndAnInvalidOneRefused) {
  const auto cfg = kalman_config();
  KalmanEstimator e(cfg);
  CalibrationState c;
  for (int i = 0; i < 3; ++i) {
    c.params.scale_per_rad_s[i] = cfg.gyro.sensors[i].scale_per_rad_s * 1.001;
    c.params.offset[i] = cfg.gyro.sensors[i].offset + 0.01 * i;
  }
  ASSERT_TRUE(e.import_calibration(c));
  // Before any data the estimator reports what it was given.
  EXPECT_DOUBLE_EQ(e.calibration().params.scale_per_rad_s[1], c.params.scale_per_rad_s[1]);
  CalibrationState bad = c;
  bad.params.scale_per_rad_s[0] = -1.0;
  EXPECT_FALSE(e.import_calibration(bad));
}

// The rate sensors' noise measured in flight goes out with the calibration (the daemon's state
// file) and comes back in: restored before the start, the model flies on it from the first block
// and the measurement goes on from it; a state that measured nothing (the ground values of a
// reset command) leaves the measurement alone; implausible figures are refused; the joint kind,
// which does not measure it, carries an imported one through, so a state survives a change of kind.
TEST(KalmanEstimator, MeasuredRateNoiseIsExportedAndRestored) {
  const auto cfg = kalman_config();
  KalmanEstimator fresh(cfg);
  EXPECT_EQ(fresh.calibration().rate_noise.measured_s, 0.0);
  CalibrationState c = fresh.calibration();
  c.rate_noise.variance_ratio = {1.44, 1.5, 2.0};
  c.rate_noise.measured_s = 600.0;
  KalmanEstimator e(cfg);
  ASSERT_TRUE(e.import_calibration(c));
  EXPECT_EQ(e.calibration().rate_noise.variance_ratio, c.rate_noise.variance_ratio);
  EXPECT_EQ(e.calibration().rate_noise.measured_s, 600.0);
  const World w;
  feed(e, w, cfg, 0.0, 20.0, 1.0);
  feed(fresh, w, cfg, 0.0, 20.0, 1.0);
  // Taken at once (counted in seconds with the model raised: from the first block on), where a
  // fresh start measures for 20 s before it may move.
  EXPECT_GE(e.counters().kalman_rate_noise_raised, 18u);
  EXPECT_EQ(fresh.counters().kalman_rate_noise_raised, 0u);
  // Noise-free sensors: the 600 s mean goes on, down by about 3 % in 18 s of new terms.
  const RateNoiseState after = e.calibration().rate_noise;
  EXPECT_GT(after.measured_s, 615.0);
  EXPECT_LT(after.measured_s, 620.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(after.variance_ratio[i], c.rate_noise.variance_ratio[i]) << i;
    EXPECT_GT(after.variance_ratio[i], 0.95 * c.rate_noise.variance_ratio[i]) << i;
  }
  CalibrationState reset;  // what a reset command imports: the ground values, no noise measured
  reset.params = c.params;
  ASSERT_TRUE(e.import_calibration(reset));
  EXPECT_EQ(e.calibration().rate_noise.variance_ratio, after.variance_ratio);
  EXPECT_EQ(e.calibration().rate_noise.measured_s, after.measured_s);
  for (const double bad : {0.0, -1.0, 101.0, std::nan("")}) {
    CalibrationState b = c;
    b.rate_noise.variance_ratio[2] = bad;
    EXPECT_FALSE(e.import_calibration(b)) << bad;
  }
  CalibrationState b = c;
  b.rate_noise.measured_s = -1.0;
  EXPECT_FALSE(e.import_calibration(b));
  JointEstimator joint(cfg);
  ASSERT_TRUE(joint.import_calibration(c));
  EXPECT_EQ(joint.calibration().rate_noise.variance_ratio, c.rate_noise.variance_ratio);
  EXPECT_EQ(joint.calibration().rate_noise.measured_s, 600.0);
}

// A calibration imported in flight reaches the outputs: every filter that runs takes it (with the
// residual model on, the outputs come from a filter other than the one that keeps the books).
TEST(KalmanEstimator, CalibrationImportedInFlightReachesTheOutputs) {
  const auto cfg = kalman_config();
  ASSERT_GT(cfg.predictor.residual_rms_rad, 0.0);
  KalmanEstimator e(cfg);
  const World w;
  feed(e, w, cfg, 0.0, 3.0, 1.0);
  EXPECT_FALSE(e.output_at(sec(3.01)).flags & kFlagOffsetCalibrated);  // 3 s: not converged yet
  CalibrationState c;
  for (int i = 0; i < 3; ++i) {
    c.params.scale_per_rad_s[i] = cfg.gyro.sensors[i].scale_per_rad_s * (1.0 + w.scale_err[i]);
    c.params.offset[i] = cfg.gyro.sensors[i].offset + cfg.gyro.sensors[i].scale_per_rad_s * w.offset_rad_s[i];
  }
  ASSERT_TRUE(e.import_calibration(c));
  EXPECT_TRUE(e.output_at(sec(3.02)).flags & kFlagOffsetCalibrated);
}

namespace {

KalmanFilter filter_with_residual() {
  KalmanFilter f;
  KalmanResidualModel m{};
  m[0] = {0.1, 6.0 * kRadPerArcsec};
  m[1] = {0.1 / 3.0, 8.0 * kRadPerArcsec};
  f.set_residual(m);
  f.reset(kQ0, sigma0());
  return f;
}

}  // namespace

// The residual terms' process noise is exact for a stationary process: with no measurement, the
// residual's covariance stays the stationary one through steps of any length.
TEST(KalmanFilter, TheResidualTermsStayStationary) {
  KalmanFilter f = filter_with_residual();
  const KfMat p0 = f.P();
  KalmanProcessNoise n;
  for (const double dt : {0.05, 0.001, 1.3, 7.0, 0.05})
    f.predict(dt, n);
  for (int k = 0; k < kKfResidualTerms; ++k)
    for (const int i : {KalmanFilter::residual_angle(k), KalmanFilter::residual_rate(k)})
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(f.P()(i + a, i + a) / p0(i + a, i + a), 1.0, 1e-9) << "state " << i + a;
  // The attitude's uncertainty includes the residual's.
  EXPECT_GT(f.attitude_cov()(0, 0), f.P()(0, 0));
}

// An axis that drops the residual keeps the estimate and its uncertainty: the residual's angle
// and rate on it move into the smooth motion.
TEST(KalmanFilter, DroppingTheResidualOnAnAxisKeepsTheEstimate) {
  KalmanFilter f = filter_with_residual();
  KalmanProcessNoise n;
  // A tracker result 20″ off about X and a rate-sensor block put something into the residual.
  f.predict(0.5, n);
  f.update_tracker(kQ0 * exp_rotvec(Vec3(20, -5, 3) * kRadPerArcsec), quat_identity(),
                   Mat3::Identity() * std::pow(2.0 * kRadPerArcsec, 2), 1e9, nullptr);
  f.update_gyro(Vec3(3, -1, 2) * kRadPerArcsec, 0.0, Vec3::Constant(std::pow(10.0 * kRadPerArcsec, 2)));
  const Quat q_before = f.attitude();
  const Vec3 w_before = f.rate();
  const Mat3 att_before = f.attitude_cov(), rate_before = f.rate_cov();
  ASSERT_GT(std::abs(f.attitude().coeffs().dot(f.q().coeffs())), 0.0);
  ASSERT_GT(angle_between(f.attitude(), f.q()) * kArcsecPerRad, 1.0);  // the residual holds part of it
  f.set_residual_axis(0, false);
  EXPECT_FALSE(f.residual_axis(0));
  EXPECT_LT(angle_between(f.attitude(), q_before) * kArcsecPerRad, 1e-3);
  EXPECT_LT((f.rate() - w_before).norm() * kArcsecPerRad, 1e-9);
  EXPECT_LT((f.attitude_cov() - att_before).norm() / att_before.norm(), 1e-9);
  EXPECT_LT((f.rate_cov() - rate_before).norm() / rate_before.norm(), 1e-9);
  // Off, that axis's residual stays at zero.
  f.predict(2.0, n);
  for (int k = 0; k < kKfResidualTerms; ++k) EXPECT_EQ(f.P()(KalmanFilter::residual_angle(k), KalmanFilter::residual_angle(k)), 0.0);
  // And back on, it starts from the stationary covariance.
  f.set_residual_axis(0, true);
  EXPECT_NEAR(f.P()(KalmanFilter::residual_angle(0), KalmanFilter::residual_angle(0)), std::pow(6.0 * kRadPerArcsec, 2), 1e-20);
}
