// What any linear predictor can do on `orbital_jitter` (bench/prediction_floor prints it).
//
// The output at t_j is predicted h = 1–2 s past the newest tracker exposure. The best linear
// prediction of a stationary Gaussian process from noisy samples is the Wiener (kriging)
// predictor, and its mean squared error is a floor for every causal linear estimator with the
// same data. The simulated control residual (sim/scenario.cpp) is, per axis, sinusoids with
// random phases at log-uniform frequencies in a band: over the ensemble its autocovariance is
// that of a process with flat power per log-frequency in the band and none outside it.
//
// Observations, per body axis: tracker epochs at t = 0, −1, …, −(n−1) s (white noise and a slow
// error of periods 60–600 s, as simulated) and, optionally, 1 s rate-sensor means ending at
// h, h − 1, … (white). The predictor carries a constant and a linear trend of unknown size (the
// orbit's pointing and rate) and is unbiased to both.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "sim/scenario.hpp"

namespace orientd::sim {

// Flat power per log-frequency over [lo, hi] and, when rolloff > 0, ∝ (f/hi)^-rolloff above hi;
// total variance rms² (arcsec²).
class ResidualSpectrum {
 public:
  ResidualSpectrum(double lo_hz, double hi_hz, double rms_arcsec, double rolloff);
  // Cov(x(t + τ), x(t)) (order 0) and its first and second derivatives in τ.
  double cov(double tau_s, int order) const;

 private:
  std::vector<double> w_rad_s_, var_;
};

struct FloorAxis {
  double white_arcsec = 0.0;  // one fused epoch's white 1σ
  double lf_arcsec = 0.0;     // the fused slow error's 1σ
};

// Per body axis, the spec's two trackers fused with their white noise's weights (information
// added in the body frame) and their slow error through the same weights.
std::array<FloorAxis, 3> fused_floor_axes(const ScenarioSpec& s);

struct FloorWeights {
  Eigen::VectorXd attitude, rate;  // over the epochs, newest first, then the rate-sensor means
};
// The Wiener weights for x(h) and ẋ(h), designed for `design`.
FloorWeights floor_weights(const ResidualSpectrum& design, const FloorAxis& ax, double h_s, int n_epochs, double gyro_1s_arcsec_s);

struct Floor {
  double attitude_arcsec = 0.0, rate_arcsec_s = 0.0;  // RMS over the horizons
};
// The predictor designed for `design`, its error evaluated under `truth`.
Floor prediction_floor(const ResidualSpectrum& design, const ResidualSpectrum& truth, const FloorAxis& ax,
                       const std::vector<double>& horizons_s, int n_epochs, double gyro_1s_arcsec_s);

// The same error for a least-squares line through the newest n_epochs epochs (equal weights),
// its value at h as the attitude and its slope as the rate: the joint kind's predictor family
// (pipeline/predictor.hpp fits lines over the newest 3, 8 or all epochs), for comparison.
Floor line_fit_error(const ResidualSpectrum& truth, const FloorAxis& ax, const std::vector<double>& horizons_s, int n_epochs);

// The residual's rate RMS per body axis that `orbital_jitter` seeds 1..seeds actually drew
// (about their mean rate, pooled), against the ensemble's sqrt(spectrum.cov(0, 2)).
Vec3 realised_residual_rate_rms(int seeds, double duration_s, double residual_arcsec);

}  // namespace orientd::sim
