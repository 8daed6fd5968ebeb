// Rate-sensor noise model that reproduces the paper's Table 1 (SiRRS01 class, sampled at 700 Hz).
//
// White noise alone cannot match Table 1: the mean over T falls as T^-0.81 from 50 ms to 1 s
// (white noise: T^-0.5) and flattens beyond 2 s. The model is the sum of three parts:
//   * anti-persistent "blue" noise: white noise through the fractional difference (1 − B)^d,
//     truncated to `fd_taps` terms (power spectrum ∝ f^(2d) at low frequency); it carries most
//     of the high-frequency power that averaging removes faster than 1/√T;
//   * white noise;
//   * a first-order Gauss–Markov process (bias-instability-like), giving the floor at long T.
// All in rad/s on each sensor's sensitive axis; channels are independent.
// The default values were fitted to Table 1 by bench/fit_gyro_noise (see docs/results.md).
#pragma once

#include <vector>

#include "sim/rng.hpp"

namespace orientd::sim {

struct GyroNoiseParams {
  double sample_rate_hz = 700.0;
  double white_sigma_rad_s = 0.0;
  double fd_d = 0.0;
  double fd_sigma_rad_s = 0.0;
  int fd_taps = 0;
  double gm_sigma_rad_s = 0.0;
  double gm_tau_s = 1.0;
};

// The fitted default (values in rad/s); see the header comment.
GyroNoiseParams default_gyro_noise();

// Every part of the noise times `factor` (the same spectrum, `factor` times the RMS): a sensor
// noisier than the one an estimator is configured for.
GyroNoiseParams scaled(GyroNoiseParams p, double factor);

// Coefficients of the truncated fractional difference (1 − B)^d, π_0 = 1.
std::vector<double> fractional_difference_taps(double d, int taps);

// Autocovariance γ(lag) of the modelled noise, lags 0..max_lag, in (rad/s)².
std::vector<double> gyro_noise_autocovariance(const GyroNoiseParams& p, int max_lag);

// Generator for one channel.
class GyroNoiseChannel {
 public:
  GyroNoiseChannel(const GyroNoiseParams& p, std::uint64_t seed);
  double next();

 private:
  GyroNoiseParams p_;
  Rng rng_;
  std::vector<double> taps_;
  // White inputs of the FD filter, newest first from pos_: a ring of n written twice (at pos_
  // and pos_ + n), so the n newest are always contiguous.
  std::vector<double> history_;
  std::size_t pos_ = 0;
  double gm_state_ = 0.0;
  double gm_phi_ = 0.0;
};

}  // namespace orientd::sim
