#include "sim/gyro_noise.hpp"

#include <cmath>

#include "pipeline/quat.hpp"

namespace orientd::sim {

GyroNoiseParams default_gyro_noise() {
  GyroNoiseParams p;
  // Fitted by bench/fit_gyro_noise against Table 1 (all three columns).
  // Analytic fit: every Table 1 entry within 8.4 % (docs/results.md).
  p.white_sigma_rad_s = 130.898 * kRadPerArcsec;
  p.fd_d = 0.63;
  p.fd_sigma_rad_s = 2919.059 * kRadPerArcsec;
  p.fd_taps = 700;
  p.gm_sigma_rad_s = 8.132 * kRadPerArcsec;
  p.gm_tau_s = 1.0;
  return p;
}

std::vector<double> fractional_difference_taps(double d, int taps) {
  std::vector<double> pi(static_cast<std::size_t>(taps > 0 ? taps : 0));
  if (pi.empty()) return pi;
  pi[0] = 1.0;
  for (int k = 1; k < taps; ++k) pi[k] = pi[k - 1] * (static_cast<double>(k - 1) - d) / static_cast<double>(k);
  return pi;
}

std::vector<double> gyro_noise_autocovariance(const GyroNoiseParams& p, int max_lag) {
  std::vector<double> g(static_cast<std::size_t>(max_lag + 1), 0.0);
  const auto taps = fractional_difference_taps(p.fd_d, p.fd_taps);
  const double fd_var = p.fd_sigma_rad_s * p.fd_sigma_rad_s;
  for (int lag = 0; lag <= max_lag; ++lag) {
    double s = 0.0;
    for (int m = 0; m + lag < static_cast<int>(taps.size()); ++m) s += taps[m] * taps[m + lag];
    g[lag] += fd_var * s;
  }
  g[0] += p.white_sigma_rad_s * p.white_sigma_rad_s;
  const double phi = std::exp(-1.0 / (p.sample_rate_hz * p.gm_tau_s));
  double r = p.gm_sigma_rad_s * p.gm_sigma_rad_s;
  for (int lag = 0; lag <= max_lag; ++lag) {
    g[lag] += r;
    r *= phi;
  }
  return g;
}

GyroNoiseChannel::GyroNoiseChannel(const GyroNoiseParams& p, std::uint64_t seed)
    : p_(p), rng_(seed), taps_(fractional_difference_taps(p.fd_d, p.fd_taps)),
      history_(taps_.size(), 0.0) {
  gm_phi_ = std::exp(-1.0 / (p.sample_rate_hz * p.gm_tau_s));
  gm_state_ = p.gm_sigma_rad_s * rng_.normal();
  // Fill the FD history so the output is stationary from the first sample.
  for (auto& h : history_) h = rng_.normal();
}

double GyroNoiseChannel::next() {
  double fd = 0.0;
  if (!taps_.empty()) {
    history_[pos_] = rng_.normal();
    // y_n = Σ π_m e_{n-m}
    const std::size_t n = taps_.size();
    std::size_t idx = pos_;
    for (std::size_t m = 0; m < n; ++m) {
      fd += taps_[m] * history_[idx];
      idx = idx == 0 ? n - 1 : idx - 1;
    }
    pos_ = (pos_ + 1) % n;
  }
  gm_state_ = gm_phi_ * gm_state_ + std::sqrt(1.0 - gm_phi_ * gm_phi_) * p_.gm_sigma_rad_s * rng_.normal();
  return p_.fd_sigma_rad_s * fd + p_.white_sigma_rad_s * rng_.normal() + gm_state_;
}

}  // namespace orientd::sim
