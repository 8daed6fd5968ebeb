// The floor of linear prediction (sim/prediction_floor.hpp) that docs/estimator.md quotes for
// `orbital_jitter`: against the closed form of a line fit's extrapolation, and against a Monte
// Carlo of the residual drawn the way sim/scenario.cpp draws it (sinusoids, not the spectrum the
// floor is computed from), with an offset and a trend the predictor must not be biased by.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/pair_fusion.hpp"
#include "sim/prediction_floor.hpp"
#include "sim/rng.hpp"
#include "sim/tracker_model.hpp"

using namespace orientd;
using namespace orientd::sim;

TEST(PredictionFloor, WhiteNoiseAloneIsTheLineFitsExtrapolation) {
  // No residual: the best unbiased linear predictor is the least-squares line through the epochs.
  // Epochs t = 0, −1, …, −9 with 2″ noise, predicted 1.5 s ahead: variance σ²(1/N + (h − t̄)²/S)
  // for the attitude and σ²/S for the rate, t̄ = −4.5, S = Σ(t − t̄)² = 82.5.
  const ResidualSpectrum none(kControlResidualLowHz, kControlResidualHighHz, 0.0, 0.0);
  const FloorAxis ax{2.0, 0.0};
  const Floor f = prediction_floor(none, none, ax, {1.5}, 10, 0.0);
  EXPECT_NEAR(f.attitude_arcsec, 2.0 * std::sqrt(0.1 + 36.0 / 82.5), 1e-3);
  EXPECT_NEAR(f.rate_arcsec_s, 2.0 / std::sqrt(82.5), 1e-4);
}

TEST(PredictionFloor, ALineFitIsTheClosedFormAndNoBetterThanTheFloor) {
  // No residual: the line through the newest 10 epochs is the closed form above (and the floor).
  const ResidualSpectrum none(kControlResidualLowHz, kControlResidualHighHz, 0.0, 0.0);
  const FloorAxis ax{2.0, 0.0};
  const Floor line = line_fit_error(none, ax, {1.5}, 10);
  EXPECT_NEAR(line.attitude_arcsec, 2.0 * std::sqrt(0.1 + 36.0 / 82.5), 1e-3);
  EXPECT_NEAR(line.rate_arcsec_s, 2.0 / std::sqrt(82.5), 1e-4);
  // The simulated residual: the Wiener predictor is the best linear one, so no line beats it, and
  // a 3-epoch line follows the residual better than a 20-epoch one (the competing windows' reason).
  const ResidualSpectrum residual(kControlResidualLowHz, kControlResidualHighHz, 10.0, 0.0);
  const FloorAxis noisy{2.0, 1.0};
  const Floor floor = prediction_floor(residual, residual, noisy, {1.05, 1.55}, 30, 0.0);
  double previous = 0.0;
  for (int n : {3, 8, 20}) {
    const Floor f = line_fit_error(residual, noisy, {1.05, 1.55}, n);
    EXPECT_GT(f.attitude_arcsec, floor.attitude_arcsec) << n << " epochs";
    EXPECT_GT(f.rate_arcsec_s, floor.rate_arcsec_s) << n << " epochs";
    EXPECT_GT(f.attitude_arcsec, previous) << n << " epochs";
    previous = f.attitude_arcsec;
  }
}

TEST(PredictionFloor, FusesTheEpochsAsTheEstimatorDoes) {
  // The floor's per-axis epoch noise is the estimator's own pair fusion of the simulated mounting.
  const ScenarioSpec spec;
  const auto axes = fused_floor_axes(spec);
  const Quat st1_from_st2 = q_st1_from_st2(spec.boresight_angle_deg);
  const Vec3 sigma = spec.tracker_sigma_arcsec * kRadPerArcsec;
  const FusedAttitude f = fuse_pair(quat_identity(), st1_from_st2, st1_from_st2.conjugate(), sigma, sigma);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(axes[a].white_arcsec, f.sigma_st1_rad[a] * kArcsecPerRad, 1e-6) << "axis " << a;
}

TEST(PredictionFloor, MatchesAMonteCarloOfTheSimulatedResidual) {
  const double rms = 10.0, h = 1.5;
  const int n_epochs = 30, draws = 3000;
  const ResidualSpectrum spectrum(kControlResidualLowHz, kControlResidualHighHz, rms, 0.0);
  const FloorAxis ax{2.0, 0.0};
  const Floor floor = prediction_floor(spectrum, spectrum, ax, {h}, n_epochs, 0.0);
  const FloorWeights w = floor_weights(spectrum, ax, h, n_epochs, 0.0);
  Rng rng(2026);
  double sq_att = 0.0, sq_rate = 0.0;
  for (int d = 0; d < draws; ++d) {
    // One axis of the residual as simulated, at a random instant, on an arbitrary pointing and
    // orbit-like rate.
    std::array<double, kControlResidualTerms> f{}, phase{};
    for (int k = 0; k < kControlResidualTerms; ++k) {
      f[k] = kControlResidualLowHz * std::pow(kControlResidualHighHz / kControlResidualLowHz, rng.uniform());
      phase[k] = rng.uniform(0.0, 2.0 * kPi);
    }
    const double a = rms * std::sqrt(2.0 / kControlResidualTerms), offset = rng.uniform(-100.0, 100.0),
                 trend = rng.uniform(-300.0, 300.0);
    auto x = [&](double t) {
      double s = offset + trend * t;
      for (int k = 0; k < kControlResidualTerms; ++k) s += a * std::sin(2.0 * kPi * f[k] * t + phase[k]);
      return s;
    };
    auto xdot = [&](double t) {
      double s = trend;
      for (int k = 0; k < kControlResidualTerms; ++k) s += a * 2.0 * kPi * f[k] * std::cos(2.0 * kPi * f[k] * t + phase[k]);
      return s;
    };
    double pa = 0.0, pr = 0.0;
    for (int i = 0; i < n_epochs; ++i) {
      const double z = x(-static_cast<double>(i)) + ax.white_arcsec * rng.normal();
      pa += w.attitude(i) * z;
      pr += w.rate(i) * z;
    }
    sq_att += std::pow(pa - x(h), 2);
    sq_rate += std::pow(pr - xdot(h), 2);
  }
  const double mc_att = std::sqrt(sq_att / draws), mc_rate = std::sqrt(sq_rate / draws);
  std::printf("floor %.3f″ %.3f″/s, Monte Carlo (%d draws) %.3f″ %.3f″/s\n", floor.attitude_arcsec, floor.rate_arcsec_s, draws,
              mc_att, mc_rate);
  // 3000 independent draws: the RMS is known to about 1.3 % (1σ).
  EXPECT_NEAR(mc_att / floor.attitude_arcsec, 1.0, 0.06);
  EXPECT_NEAR(mc_rate / floor.rate_arcsec_s, 1.0, 0.06);
}
