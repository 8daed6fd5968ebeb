// The attitude-control residual model behind the joint kind's kriged fit (pipeline/residual_model.hpp):
// its tabulated covariance against the spectrum it stands for, the prediction against the
// weighted line it must become when there is no residual, and its stated error against a Monte
// Carlo of data drawn from the model, with an offset and a trend it must not be biased by.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/polyfit.hpp"
#include "pipeline/residual_model.hpp"
#include "sim/rng.hpp"

using namespace orientd;

namespace {
constexpr double kBand = 0.1, kRms = 10.0 * kRadPerArcsec;
constexpr std::array<double, kKrigePoints> kAt{1.0, 2.0, 3.0};
KrigeWeights& fresh() {
  static KrigeWeights w;
  w = KrigeWeights{};
  return w;
}

// The model's power per frequency: flat per log-frequency from kLowHz to the band, (f/band)^-4
// above, up to 40× the band; the integral by many log-spaced points.
double direct_cov(double tau_s) {
  const int n = 200000;
  const double l0 = std::log(ResidualCovariance::kLowHz), l1 = std::log(40.0 * kBand);
  double s = 0.0, total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double f = std::exp(l0 + (k + 0.5) * (l1 - l0) / n);
    const double p = f <= kBand ? 1.0 : std::pow(f / kBand, -ResidualCovariance::kRolloff);
    s += p * std::cos(2.0 * kPi * f * tau_s);
    total += p;
  }
  return s / total * kRms * kRms;
}
}  // namespace

TEST(ResidualModel, TheTableIsItsSpectrumsCovariance) {
  const ResidualCovariance c(kRms, kBand);
  EXPECT_NEAR(c.variance(), kRms * kRms, 1e-6 * kRms * kRms);
  for (double tau : {0.37, 1.0, 2.51, 7.77, 30.0, 64.9}) {
    EXPECT_NEAR(c.at(tau), direct_cov(tau), 1e-3 * kRms * kRms) << "lag " << tau;
    EXPECT_EQ(c.at(tau), c.at(-tau));
  }
  // Beyond the table, and not a number: its last value, never outside it.
  EXPECT_EQ(c.at(1e300), c.at(ResidualCovariance::kMaxLag_s + 0.1));
  EXPECT_EQ(c.at(std::nan("")), c.at(1e300));
  // A residual at up to 0.1 Hz decorrelates within seconds: half its variance by about 2 s.
  EXPECT_GT(c.at(1.0), 0.5 * c.variance());
  EXPECT_LT(c.at(5.0), 0.5 * c.variance());
}

TEST(ResidualModel, WithoutAResidualItIsTheWeightedLine) {
  // A residual of 1 µas against 2″ epochs: the prediction is the least-squares line through the
  // epochs (weighted by 1/σ²), its error that line's.
  const ResidualCovariance none(1e-6 * kRadPerArcsec, kBand);
  const int n = 12;
  std::array<double, n> x{};
  std::array<Vec3, n> y{}, w{};
  for (int i = 0; i < n; ++i) {
    x[i] = -(n - 1 - i) * 1.0;
    y[i] = Vec3(3.0 + 0.5 * x[i] + std::sin(1.7 * i), -2.0 + std::cos(2.3 * i), 0.1 * i * i) * kRadPerArcsec;
    w[i] = Vec3(1.0 / 4.0, 1.0 / 9.0, i % 2 ? 1.0 / 4.0 : 1.0) / (kRadPerArcsec * kRadPerArcsec);
  }
  KrigedPrediction p;
  ASSERT_TRUE(krige(none, x.data(), y.data(), w.data(), n, kAt, p, fresh()));
  const WeightedPoly3 line = fit_poly3_weighted(x.data(), y.data(), w.data(), n, 1);
  for (int k = 0; k < kKrigePoints; ++k)
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p.value[k][a], line.poly.eval(kAt[k])[a], 1e-6 * kRadPerArcsec) << k << " " << a;
      EXPECT_NEAR(p.variance[k][a], line.variance_at(kAt[k])[a], 1e-4 * line.variance_at(kAt[k])[a]) << k << " " << a;
    }
  // Too few epochs: refused. Epochs older than the table: left out, as if not given.
  EXPECT_FALSE(krige(none, x.data(), y.data(), w.data(), 2, kAt, p, fresh()));
  std::array<double, n> old = x;
  old[0] = -200.0;
  KrigedPrediction without_oldest;
  ASSERT_TRUE(krige(none, old.data(), y.data(), w.data(), n, kAt, p, fresh()));
  ASSERT_TRUE(krige(none, x.data() + 1, y.data() + 1, w.data() + 1, n - 1, kAt, without_oldest, fresh()));
  for (int k = 0; k < kKrigePoints; ++k) EXPECT_EQ(p.value[k], without_oldest.value[k]);
}

TEST(ResidualModel, ItsStatedErrorIsItsErrorOnDataFromTheModel) {
  // Draws of a process with the model's spectrum (sinusoids at frequencies drawn from it, random
  // phases), on an arbitrary pointing and orbit-like rate, 20 epochs with 2″ noise.
  const ResidualCovariance c(kRms, kBand);
  const int n = 20, draws = 3000, terms = 40;
  const double noise = 2.0 * kRadPerArcsec;
  std::array<double, n> x{};
  std::array<Vec3, n> w{};
  for (int i = 0; i < n; ++i) {
    x[i] = -(n - 1 - i) * 1.0;
    w[i] = Vec3::Constant(1.0 / (noise * noise));
  }
  const double flat = std::log(kBand / ResidualCovariance::kLowHz), roll = (1.0 - std::pow(40.0, -4.0)) / 4.0;
  sim::Rng rng(2027);
  KrigeWeights reused;  // the same layout every draw: computed once, then reused
  std::array<double, kKrigePoints> sq{}, stated{};
  for (int d = 0; d < draws; ++d) {
    std::array<double, terms> f{}, ph{};
    for (int k = 0; k < terms; ++k) {
      // The flat part log-uniform, the roll-off part ∝ f^-5 (power per frequency), by their weights.
      if (rng.uniform() < flat / (flat + roll))
        f[k] = ResidualCovariance::kLowHz * std::exp(flat * rng.uniform());
      else
        f[k] = kBand * std::pow(1.0 - rng.uniform() * (1.0 - std::pow(40.0, -4.0)), -0.25);
      ph[k] = rng.uniform(0.0, 2.0 * kPi);
    }
    const double amp = kRms * std::sqrt(2.0 / terms), offset = rng.uniform(-1e-3, 1e-3), trend = rng.uniform(-1e-3, 1e-3);
    auto truth = [&](double t) {
      double s = offset + trend * t;
      for (int k = 0; k < terms; ++k) s += amp * std::sin(2.0 * kPi * f[k] * t + ph[k]);
      return s;
    };
    std::array<Vec3, n> y{};
    for (int i = 0; i < n; ++i) y[i] = Vec3(truth(x[i]) + noise * rng.normal(), 0.0, 0.0);
    KrigedPrediction p;
    ASSERT_TRUE(krige(c, x.data(), y.data(), w.data(), n, kAt, p, reused));
    for (int k = 0; k < kKrigePoints; ++k) {
      sq[k] += std::pow(p.value[k].x() - truth(kAt[k]), 2);
      stated[k] = p.variance[k].x();
    }
  }
  for (int k = 0; k < kKrigePoints; ++k) {
    const double rms = std::sqrt(sq[k] / draws) * kArcsecPerRad, said = std::sqrt(stated[k]) * kArcsecPerRad;
    std::printf("%.0f s ahead: RMS %.3f″ over %d draws, stated %.3f″\n", kAt[k], rms, draws, said);
    // 3000 draws: the RMS is known to about 1.3 % (1σ).
    EXPECT_NEAR(rms / said, 1.0, 0.06) << kAt[k] << " s ahead";
  }
}

TEST(ResidualModel, WeightsAreReusedOnlyForTheSameLayout) {
  // Epochs once a second: the next epoch's layout is the same within 0.5 ms and 0.5 % of the
  // noise, and the kept weights give what fresh ones would, to 0.01″ (3 mas measured). A
  // layout 0.1 s off is computed anew.
  const ResidualCovariance c(kRms, kBand);
  const int n = 20;
  std::array<double, n> x{}, jittered{}, shifted{};
  std::array<Vec3, n> y{}, w{}, w_jittered{};
  for (int i = 0; i < n; ++i) {
    x[i] = -(n - 1 - i) * 1.0;
    jittered[i] = x[i] + (i % 3 - 1) * 0.5e-3;
    shifted[i] = x[i] + (i == n - 2 ? 0.1 : 0.0);
    y[i] = Vec3(std::sin(0.3 * i), std::cos(0.2 * i), 0.05 * i) * 10.0 * kRadPerArcsec;
    w[i] = Vec3::Constant(1.0 / std::pow(2.0 * kRadPerArcsec, 2));
    w_jittered[i] = w[i] * (1.0 + (i % 2 ? 0.005 : -0.005));
  }
  KrigeWeights kept;
  KrigedPrediction first, reused, recomputed, moved, moved_fresh;
  ASSERT_TRUE(krige(c, x.data(), y.data(), w.data(), n, kAt, first, kept));
  ASSERT_TRUE(krige(c, jittered.data(), y.data(), w_jittered.data(), n, kAt, reused, kept));
  EXPECT_EQ(kept.x[0], x[0]);  // not recomputed
  ASSERT_TRUE(krige(c, jittered.data(), y.data(), w_jittered.data(), n, kAt, recomputed, fresh()));
  for (int k = 0; k < kKrigePoints; ++k)
    EXPECT_LT((reused.value[k] - recomputed.value[k]).cwiseAbs().maxCoeff(), 1e-2 * kRadPerArcsec) << k;
  ASSERT_TRUE(krige(c, shifted.data(), y.data(), w.data(), n, kAt, moved, kept));
  ASSERT_TRUE(krige(c, shifted.data(), y.data(), w.data(), n, kAt, moved_fresh, fresh()));
  EXPECT_EQ(kept.x[n - 2], shifted[n - 2]);  // recomputed
  for (int k = 0; k < kKrigePoints; ++k) EXPECT_EQ(moved.value[k], moved_fresh.value[k]) << k;
}

// The kalman kind's state-space terms reproduce the model's structure function (the motion over
// a lag) where the prediction needs it: within 25 % at every lag from 0.5 to 20 s, 12 % RMS.
// (A fit of the power per log-frequency overstated it by 45 % at 1 s.)
TEST(ResidualModel, TheStateSpaceTermsMoveLikeTheModel) {
  const double rms = 10.0 * kRadPerArcsec, band = 0.1;
  const ResidualCovariance cov(rms, band);
  double f0[2], sigma[2];
  residual_terms(rms, band, 2, f0, sigma);
  EXPECT_DOUBLE_EQ(f0[0], 0.1);
  EXPECT_NEAR(f0[1], 0.1 / 3.0, 1e-12);
  double sum2 = 0.0;
  int n = 0;
  for (double tau = 0.5; tau <= 20.0; tau += 0.5) {
    const double model = 2.0 * (cov.at(0.0) - cov.at(tau));
    double terms = 0.0;
    for (int k = 0; k < 2; ++k) {
      const double a = 2.0 * kPi * f0[k] / std::sqrt(2.0);
      terms += 2.0 * sigma[k] * sigma[k] * (1.0 - std::exp(-a * tau) * (std::cos(a * tau) + std::sin(a * tau)));
    }
    const double rel = terms / model - 1.0;
    EXPECT_LT(std::abs(rel), 0.25) << "lag " << tau << " s";
    sum2 += rel * rel;
    ++n;
  }
  EXPECT_LT(std::sqrt(sum2 / n), 0.12);
  // No residual, no terms.
  residual_terms(0.0, band, 2, f0, sigma);
  EXPECT_EQ(sigma[0], 0.0);
  EXPECT_EQ(sigma[1], 0.0);
}
