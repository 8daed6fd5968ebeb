#include "sim/gyro_noise.hpp"

#include <cmath>
#include <cstring>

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

GyroNoiseParams scaled(GyroNoiseParams p, double factor) {
  p.white_sigma_rad_s *= factor;
  p.fd_sigma_rad_s *= factor;
  p.gm_sigma_rad_s *= factor;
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
      history_(2 * taps_.size(), 0.0) {
  gm_phi_ = std::exp(-1.0 / (p.sample_rate_hz * p.gm_tau_s));
  gm_state_ = p.gm_sigma_rad_s * rng_.normal();
  // Fill the FD history so the output is stationary from the first sample. The i-th draw is
  // the input of age n − i at the first next() (the 0th is overwritten by it).
  const std::size_t n = taps_.size();
  for (std::size_t i = 0; i < n; ++i) history_[n - 1 - i] = history_[2 * n - 1 - i] = rng_.normal();
}

double GyroNoiseChannel::next() {
  double fd = 0.0;
  const std::size_t n = taps_.size();
  if (n > 0) {
    // The newest input goes in front of the window; both copies keep the window contiguous.
    pos_ = pos_ == 0 ? n - 1 : pos_ - 1;
    history_[pos_] = history_[pos_ + n] = rng_.normal();
    // y_n = Σ π_m e_{n-m}: eight partial sums (m mod 8) in two-lane vectors, added in a fixed
    // order, so the result is the same on every machine and compiler (GCC's vector extension;
    // lanes are plain IEEE doubles, SSE2 on x86-64, NEON on arm64, scalar code elsewhere). Eight
    // independent chains, not four: the sum is limited by the add's latency, and this filter
    // (700 taps, three sensors, 700 Hz) was a third of an accuracy test's time.
    using V2 = double __attribute__((vector_size(16)));
    const double* e = history_.data() + pos_;
    const double* pi = taps_.data();
    V2 acc[4] = {};
    std::size_t m = 0;
    for (; m + 8 <= n; m += 8)
      for (std::size_t k = 0; k < 4; ++k) {
        V2 a, b;
        std::memcpy(&a, pi + m + 2 * k, sizeof a);  // unaligned loads
        std::memcpy(&b, e + m + 2 * k, sizeof b);
        acc[k] += a * b;
      }
    double tail = 0.0;
    for (; m < n; ++m) tail += pi[m] * e[m];
    const V2 s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    fd = (s[0] + s[1]) + tail;
  }
  gm_state_ = gm_phi_ * gm_state_ + std::sqrt(1.0 - gm_phi_ * gm_phi_) * p_.gm_sigma_rad_s * rng_.normal();
  return p_.fd_sigma_rad_s * fd + p_.white_sigma_rad_s * rng_.normal() + gm_state_;
}

}  // namespace orientd::sim
