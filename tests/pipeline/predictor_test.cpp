#include "pipeline/predictor.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {
Timestamp sec(double s) { return Timestamp::from_ns(std::llround(s * 1e9)); }
const Quat q0 = exp_rotvec(Vec3(0.3, -1.0, 2.0));
Quat attitude(double t, const Vec3& w) { return q0 * exp_rotvec(w * t); }
}  // namespace

TEST(Predictor, NoPredictionBelowM0ThenExactForConstantRate) {
  PredictorConfig cfg;
  Predictor p(cfg);
  const Vec3 w = Vec3(0, -0.0667, 0.01) * kRadPerDeg;
  for (int k = 0; k < cfg.m0 - 1; ++k) {
    p.add(sec(k), attitude(k, w), cfg.accept_rad);
    EXPECT_FALSE(p.predict(sec(k + 1.5)).has_value());
  }
  for (int k = cfg.m0 - 1; k < 30; ++k) p.add(sec(k), attitude(k, w), cfg.accept_rad);
  EXPECT_EQ(p.window(), cfg.m_max);
  const auto q = p.predict(sec(30.5));
  ASSERT_TRUE(q.has_value());
  EXPECT_LT(angle_between(*q, attitude(30.5, w)) * kArcsecPerRad, 0.01);
  EXPECT_NEAR(q->norm(), 1.0, 1e-15);
}

TEST(Predictor, ConditionFourCutsWindowAndPauses) {
  PredictorConfig cfg;
  Predictor p(cfg);
  const Vec3 w = Vec3(0.1, 0, 0) * kRadPerDeg;
  for (int k = 0; k < 25; ++k) p.add(sec(k), attitude(k, w), cfg.accept_rad);
  // A 10″ jump breaks condition (4) (ξ = 6″).
  const Quat jumped = attitude(25, w) * exp_rotvec(Vec3(10, 0, 0) * kRadPerArcsec);
  EXPECT_EQ(p.add(sec(25), jumped, cfg.accept_rad), Predictor::AddResult::kCut);
  EXPECT_EQ(p.window(), cfg.m0);
  EXPECT_FALSE(p.predict(sec(26)).has_value());  // paused until (4) holds again
}

TEST(Predictor, QuadraticFollowsUniformAcceleration) {
  PredictorConfig cfg;
  cfg.order = 2;
  Predictor p(cfg);
  const Vec3 axis = Vec3(0.2, 0.3, 1).normalized();
  const double a = 0.05 * kRadPerDeg;  // rad/s²
  auto att = [&](double t) { return q0 * exp_rotvec(axis * (0.5 * a * t * t)); };
  for (int k = 0; k < 20; ++k) p.add(sec(k), att(k), cfg.accept_rad);
  const auto q = p.predict(sec(20.5));
  ASSERT_TRUE(q);
  EXPECT_LT(angle_between(*q, att(20.5)) * kArcsecPerRad, 0.05);
  EXPECT_TRUE(p.agrees(*q, att(20.5)));
  EXPECT_FALSE(p.agrees(*q, att(20.5) * exp_rotvec(Vec3(0, 100, 0) * kRadPerArcsec)));
}

TEST(Predictor, LongGapRestartsWindow) {
  PredictorConfig cfg;
  Predictor p(cfg);
  for (int k = 0; k < 10; ++k) p.add(sec(k), attitude(k, Vec3::Zero()), cfg.accept_rad);
  EXPECT_EQ(p.add(sec(100), attitude(100, Vec3::Zero()), cfg.accept_rad), Predictor::AddResult::kRestarted);
  EXPECT_EQ(p.window(), 1);
}

TEST(Predictor, CutByNoiseIsUndoneWhenTheNextEpochFollowsTheOldFit) {
  PredictorConfig cfg;
  Predictor p(cfg);
  const Vec3 w = Vec3(0, -0.0667, 0) * kRadPerDeg;
  for (int k = 0; k < 25; ++k) p.add(sec(k), attitude(k, w), cfg.accept_rad);
  // Condition (6) failed (the gyro's noise), then the next epoch is on the old motion.
  p.cut();
  EXPECT_EQ(p.window(), cfg.m0);
  EXPECT_EQ(p.add(sec(25), attitude(25, w), cfg.accept_rad), Predictor::AddResult::kRestored);
  EXPECT_EQ(p.window(), cfg.m_max);
  EXPECT_TRUE(p.predict(sec(26)).has_value());
}

TEST(Predictor, CutByARealChangeOfMotionStands) {
  PredictorConfig cfg;
  Predictor p(cfg);
  const Vec3 w = Vec3(0, -0.0667, 0) * kRadPerDeg;
  for (int k = 0; k < 25; ++k) p.add(sec(k), attitude(k, w), cfg.accept_rad);
  p.cut();
  // The motion changed: 0.1°/s more about X from t = 24 s.
  const Quat moved = attitude(25, w) * exp_rotvec(Vec3(0.1, 0, 0) * kRadPerDeg);
  EXPECT_NE(p.add(sec(25), moved, cfg.accept_rad), Predictor::AddResult::kRestored);
  EXPECT_LE(p.window(), cfg.m0);
  EXPECT_FALSE(p.predict(sec(26)).has_value());
}
