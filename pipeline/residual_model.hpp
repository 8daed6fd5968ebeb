// Beyond the paper: a model of the attitude-control residual, and the best linear prediction of
// it from the tracker epochs (kriging), for the joint kind's competing fits (pipeline/predictor.hpp).
//
// A spacecraft in fine pointing is never still: its attitude control leaves a residual of some
// arcseconds at the loop's frequencies, and the output is predicted 1–2 s past the newest epoch.
// Lines through the newest epochs follow it only as far as it is straight. The residual is
// modelled per axis as a stationary random process whose power is flat per log-frequency from
// kLowHz up to the loop's bandwidth `band_hz` and falls as (f / band)^-4 above: a control loop's
// residual rolls off smoothly, and a predictor built for a smooth roll-off stays close to its best
// when the bandwidth it assumes is 2× off, where one built for a sharp edge loses more than it
// gains (bench/prediction_floor; docs/estimator.md, Stage 6). Its autocovariance is tabulated once
// at construction.
//
// The prediction (universal kriging, unbiased to the orbit's pointing and rate: a constant and a
// trend of unknown size per axis) weighs each epoch by the model and the epochs' own noise, so it
// follows the residual where the data show it and averages the noise where they do not. Its mean
// squared error under the model is the variance it states.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "pipeline/quat.hpp"

namespace orientd {

// The residual's shape: power per log-frequency at f, flat up to band_hz and ∝ (f / band)^-rolloff
// above, where a spectrum built from it stops at kResidualTopFactor × band. The model below uses
// rolloff = ResidualCovariance::kRolloff; sim/prediction_floor.hpp evaluates others against it.
inline constexpr double kResidualTopFactor = 40.0;
double residual_power_per_log_hz(double f_hz, double band_hz, double rolloff);

class ResidualCovariance {
 public:
  static constexpr double kLowHz = 0.005;       // slower than this the window's trend absorbs it
  static constexpr double kRolloff = 4.0;       // power per log-frequency ∝ (f / band)^-4 above the band
  static constexpr double kStep_s = 0.1;        // table step (linear interpolation: within 0.05 % of the variance)
  static constexpr double kMaxLag_s = 65.0;     // table span (20 epochs at 1 Hz span 19 s); older epochs are left out

  // rms_rad: the residual's RMS per axis; band_hz > kLowHz.
  ResidualCovariance(double rms_rad, double band_hz);
  // Cov(x(t + τ), x(t)), rad²; beyond kMaxLag_s the table's last value.
  double at(double tau_s) const;
  double variance() const { return table_.front(); }

 private:
  std::vector<double> table_;
};

// The same residual as a sum of `n_terms` second-order (Butterworth) processes at band_hz·3^-k,
// k = 0 … n_terms − 1, for a state-space filter (the kalman kind, pipeline/kalman_filter.hpp):
// their variances are the least-squares fit of their summed structure function
// D(τ) = E[(x(t + τ) − x(t))²] to the model's at lags 0.5 … 20 s, relative at each lag: the
// motion over the prediction's reach (1–2 s) and over the window the trackers pin it with. What
// the terms leave out is slow (a trend over 20 s) and left to the filter's smooth motion.
// Writes f0_hz[k] and sigma_rad[k]; a term the fit gives no power has sigma 0.
void residual_terms(double rms_rad, double band_hz, int n_terms, double* f0_hz, double* sigma_rad);

inline constexpr int kKrigeMaxEpochs = 64;
inline constexpr int kKrigePoints = 3;

struct KrigedPrediction {
  std::array<Vec3, kKrigePoints> value{};     // per axis, at the requested times
  std::array<Vec3, kKrigePoints> variance{};  // per axis, rad² (the model's mean squared error)
};

// The kriging weights of one epoch layout, kept between calls: with epochs once a second they
// are the same from one epoch to the next, and recomputing them (two Cholesky factorisations of
// 20 × 20) cost more than the rest of the joint kind's epoch. Reused while the epochs' times are
// within kReuseTime_s and their weights within kReuseWeight (relative) of those they were
// computed for: half a millisecond of the epochs' times and 0.5 % of their noise variance changed
// a 10″ prediction by 3 milliarcseconds (residual_model_test).
struct KrigeWeights {
  static constexpr double kReuseTime_s = 1e-3;
  static constexpr double kReuseWeight = 0.01;
  bool valid = false;
  int n = 0;
  std::array<double, kKrigePoints> x_at{};
  std::array<double, kKrigeMaxEpochs> x{};
  std::array<Vec3, kKrigeMaxEpochs> w{};
  std::array<std::array<std::array<double, kKrigeMaxEpochs>, 3>, kKrigePoints> weight{};  // [point][axis][epoch]
  std::array<Vec3, kKrigePoints> variance{};
};

// The prediction at x_at[] from n epochs (x seconds, ascending, y per axis, w = 1/σ² per axis),
// per axis. Epochs further than kMaxLag_s from a prediction time are left out. False (and
// nothing written) if fewer than 3 remain, n exceeds kKrigeMaxEpochs, or the system is singular.
// `weights` holds the layout's weights between calls (computed anew when it does not match).
bool krige(const ResidualCovariance& cov, const double* x, const Vec3* y, const Vec3* w, int n,
           const std::array<double, kKrigePoints>& x_at, KrigedPrediction& out, KrigeWeights& weights);

}  // namespace orientd
