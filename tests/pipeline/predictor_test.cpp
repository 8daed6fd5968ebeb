#include "pipeline/predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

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

// Competing windows: motion that bends within the window (a 10″, 0.05 Hz oscillation about X,
// like an attitude-control residual) hands that axis to a shorter fit, which predicts it better;
// the smooth axes keep the whole window. With shortest_window = 0 the paper's single window.
namespace {
Quat wobbling(double t, const Vec3& w) {
  const double wobble_rad = 10.0 * kRadPerArcsec * std::sin(2.0 * kPi * 0.05 * t);
  return attitude(t, w) * exp_rotvec(Vec3(wobble_rad, 0, 0));
}
double x_miss_arcsec(const Predictor& p, double t, const Vec3& w) {
  const auto q = p.predict(sec(t));
  EXPECT_TRUE(q.has_value());
  if (!q) return 1e9;
  return std::abs(log_rotvec(wobbling(t, w).conjugate() * *q)[0]) * kArcsecPerRad;
}
}  // namespace

TEST(Predictor, ShortFitTakesTheAxisWhoseMotionBendsWithinTheWindow) {
  const Vec3 w = Vec3(0, -0.0667, 0) * kRadPerDeg;
  PredictorConfig single_cfg;
  single_cfg.shortest_window = 0;
  PredictorConfig competing_cfg;  // the default: 3, geometric mean 8, whole window 20
  ASSERT_EQ(competing_cfg.shortest_window, 3);
  Predictor single(single_cfg), competing(competing_cfg);
  double single_sq = 0, competing_sq = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 xi = Vec3::Constant(60.0 * kRadPerArcsec);  // wide: no cuts, only the fits compete
    if (k >= 40) {
      single_sq += std::pow(x_miss_arcsec(single, k + 1.5, w), 2);
      competing_sq += std::pow(x_miss_arcsec(competing, k + 1.5, w), 2);
      ++n;
    }
    single.add(sec(k), wobbling(k, w), xi);
    competing.add(sec(k), wobbling(k, w), xi);
  }
  const double single_rms = std::sqrt(single_sq / n), competing_rms = std::sqrt(competing_sq / n);
  std::printf("10″ at 0.05 Hz about X, 1.5 s ahead: single window %.2f″, competing %.2f″\n", single_rms, competing_rms);
  // Noise-free, a 20-epoch line lags the 20 s oscillation by several arcseconds; 3 epochs follow it.
  EXPECT_GT(single_rms, 4.0);
  EXPECT_LT(competing_rms, 0.5 * single_rms);
  EXPECT_LT(competing.effective_window()[0], competing_cfg.m_max);  // X: a shorter fit
  EXPECT_EQ(single.effective_window()[0], single_cfg.m_max);
}

TEST(Predictor, NoisySmoothMotionKeepsTheWholeWindow) {
  // 2″ white noise on a constant rate: every shorter fit only adds noise. The competing windows
  // must cost next to nothing there, and the whole window must predict nearly always.
  const Vec3 w = Vec3(0.01, -0.0667, 0.02) * kRadPerDeg;
  PredictorConfig single_cfg;
  single_cfg.shortest_window = 0;
  const PredictorConfig cfg;
  Predictor single(single_cfg), competing(cfg);
  std::uint64_t state = 12345;
  auto gauss = [&] {  // Box–Muller on a 64-bit LCG: deterministic on every standard library
    auto u = [&] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return (static_cast<double>(state >> 11) + 0.5) / 9007199254740992.0;
    };
    return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * kPi * u());
  };
  double single_sq = 0, competing_sq = 0;
  int shorter = 0, n = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k >= 40) {
      const double t = k + 1.5;
      const auto qs = single.predict(sec(t)), qc = competing.predict(sec(t));
      if (qs && qc) {  // both predict (not paused after a 3σ cut)
        single_sq += std::pow(angle_between(*qs, attitude(t, w)), 2);
        competing_sq += std::pow(angle_between(*qc, attitude(t, w)), 2);
        for (int a = 0; a < 3; ++a) shorter += competing.effective_window()[a] < cfg.m_max;
        ++n;
      }
    }
    const Quat measured = attitude(k, w) * exp_rotvec(Vec3(gauss(), gauss(), gauss()) * 2.0 * kRadPerArcsec);
    single.add(sec(k), measured, Vec3::Constant(6.0 * kRadPerArcsec), Vec3::Constant(2.0 * kRadPerArcsec));
    competing.add(sec(k), measured, Vec3::Constant(6.0 * kRadPerArcsec), Vec3::Constant(2.0 * kRadPerArcsec));
  }
  const double single_rms = std::sqrt(single_sq / n) * kArcsecPerRad;
  const double competing_rms = std::sqrt(competing_sq / n) * kArcsecPerRad;
  std::printf("noisy smooth motion: single %.3f″, competing %.3f″, shorter fit on %.1f %% of axis-epochs\n", single_rms,
              competing_rms, 100.0 * shorter / (3.0 * n));
  EXPECT_LT(competing_rms, 1.05 * single_rms);
  EXPECT_LT(shorter, 3 * n / 10);
}

TEST(Predictor, TheResidualModelFollowsAControlResidual) {
  // A control residual as sim/scenario.cpp draws it (six sinusoids per axis at log-uniform
  // frequencies in 0.005–0.1 Hz, 10″ RMS) about X, 2″ epochs, ξ 8″: the residual model's fit
  // predicts it 1–2 s ahead better than the lines alone.
  PredictorConfig lines_cfg;
  lines_cfg.residual_rms_rad = 0.0;
  const PredictorConfig cfg;  // the default: 10″, 0.1 Hz
  std::uint64_t state = 777;
  auto u = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(state >> 11) + 0.5) / 9007199254740992.0;
  };
  auto gauss = [&] { return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * kPi * u()); };
  const Vec3 w = Vec3(0, -0.0667, 0) * kRadPerDeg;
  double lines_sq = 0, model_sq = 0;
  int n = 0;
  for (int draw = 0; draw < 20; ++draw) {
    Predictor lines(lines_cfg), model(cfg);
    std::array<double, 6> f{}, ph{};
    for (int k = 0; k < 6; ++k) {
      f[k] = 0.005 * std::pow(20.0, u());
      ph[k] = 2.0 * kPi * u();
    }
    auto x_rad = [&](double t) {
      double s = 0;
      for (int k = 0; k < 6; ++k) s += 10.0 * std::sqrt(2.0 / 6.0) * std::sin(2.0 * kPi * f[k] * t + ph[k]);
      return s * kRadPerArcsec;
    };
    auto truth = [&](double t) { return attitude(t, w) * exp_rotvec(Vec3(x_rad(t), 0, 0)); };
    for (int k = 0; k < 300; ++k) {
      if (k >= 60)
        for (double h = 1.05; h < 2.0; h += 0.1) {
          const auto ql = lines.predict(sec(k - 1 + h)), qm = model.predict(sec(k - 1 + h));
          if (!ql || !qm) continue;
          lines_sq += std::pow(log_rotvec(truth(k - 1 + h).conjugate() * *ql)[0], 2);
          model_sq += std::pow(log_rotvec(truth(k - 1 + h).conjugate() * *qm)[0], 2);
          ++n;
        }
      const Quat measured = truth(k) * exp_rotvec(Vec3(gauss(), gauss(), gauss()) * 2.0 * kRadPerArcsec);
      const Vec3 xi = Vec3::Constant(8.0 * kRadPerArcsec), sigma = Vec3::Constant(2.0 * kRadPerArcsec);
      lines.add(sec(k), measured, xi, sigma);
      model.add(sec(k), measured, xi, sigma);
    }
  }
  const double lines_rms = std::sqrt(lines_sq / n) * kArcsecPerRad, model_rms = std::sqrt(model_sq / n) * kArcsecPerRad;
  std::printf("control residual about X, 1–2 s ahead: lines %.3f″, with the residual model %.3f″ (%d outputs)\n", lines_rms,
              model_rms, n);
  EXPECT_LT(model_rms, 0.95 * lines_rms);
}
