#include "pipeline/residual_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace orientd {

namespace {

// Log-spaced frequencies from kLowHz to kResidualTopFactor × the band (the roll-off has fallen by
// 40^-4 there); 400 keep the table within 0.1 % of the spectrum's integral over its span
// (residual_model_test) and its construction at 3.2 M instructions (callgrind), once.
constexpr int kSpectrumPoints = 400;

// Right-hand sides: the covariances with the prediction points and the trend (1, x).
constexpr int kRhs = kKrigePoints + 2;
}  // namespace

double residual_power_per_log_hz(double f_hz, double band_hz, double rolloff) {
  return f_hz <= band_hz ? 1.0 : std::pow(f_hz / band_hz, -rolloff);
}

ResidualCovariance::ResidualCovariance(double rms_rad, double band_hz) {
  const auto n_lags = static_cast<std::size_t>(std::ceil(kMaxLag_s / kStep_s)) + 2;
  table_.assign(n_lags, 0.0);
  const double l0 = std::log(kLowHz), l1 = std::log(kResidualTopFactor * band_hz);
  std::vector<double> freq(kSpectrumPoints), power(kSpectrumPoints);
  double total = 0.0;
  for (int k = 0; k < kSpectrumPoints; ++k) {
    freq[k] = std::exp(l0 + (k + 0.5) * (l1 - l0) / kSpectrumPoints);
    power[k] = residual_power_per_log_hz(freq[k], band_hz, kRolloff);
    total += power[k];
  }
  for (int k = 0; k < kSpectrumPoints; ++k) {
    const double v = power[k] * rms_rad * rms_rad / total;
    // cos(2πf·i·step) by the three-term recurrence cos((i+1)θ) = 2cosθ·cos(iθ) − cos((i−1)θ),
    // whose rounding grows only linearly over the table's 652 steps.
    const double theta = 2.0 * kPi * freq[k] * kStep_s;
    const double two_cos = 2.0 * std::cos(theta);
    double prev = std::cos(theta), cur = 1.0;  // cos(−θ), cos(0)
    for (std::size_t i = 0; i < n_lags; ++i) {
      table_[i] += v * cur;
      const double next = two_cos * cur - prev;
      prev = cur;
      cur = next;
    }
  }
}

void residual_terms(double rms_rad, double band_hz, int n_terms, double* f0_hz, double* sigma_rad) {
  if (n_terms <= 0) return;
  constexpr int kMaxTerms = 8;
  constexpr double kLagStep_s = 0.5, kLagMax_s = 20.0;
  n_terms = std::min(n_terms, kMaxTerms);
  for (int k = 0; k < n_terms; ++k) {
    f0_hz[k] = band_hz * std::pow(3.0, -k);
    sigma_rad[k] = 0.0;
  }
  if (!(rms_rad > 0.0) || !(band_hz > 0.0)) return;
  const ResidualCovariance cov(rms_rad, band_hz);
  // A unit-variance term's structure function: 2(1 − e^{−a|τ|}(cos aτ + sin a|τ|)), a = ω0/√2.
  const auto term_structure = [](double tau, double f0) {
    const double a = 2.0 * kPi * f0 / std::sqrt(2.0);
    return 2.0 * (1.0 - std::exp(-a * tau) * (std::cos(a * tau) + std::sin(a * tau)));
  };
  bool active[kMaxTerms];
  for (int k = 0; k < n_terms; ++k) active[k] = true;
  // Least squares, relative to the model's structure function at each lag; a term the fit gives
  // negative power is dropped and the rest refitted.
  for (int round = 0; round < n_terms; ++round) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_terms, n_terms);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n_terms);
    for (double tau = kLagStep_s; tau <= kLagMax_s + 1e-9; tau += kLagStep_s) {
      const double target = 2.0 * (cov.at(0.0) - cov.at(tau));
      for (int k = 0; k < n_terms; ++k) {
        if (!active[k]) continue;
        const double gk = term_structure(tau, f0_hz[k]) / target;
        b[k] += gk;
        for (int m = 0; m < n_terms; ++m)
          if (active[m]) a(k, m) += gk * term_structure(tau, f0_hz[m]) / target;
      }
    }
    for (int k = 0; k < n_terms; ++k)
      if (!active[k]) a(k, k) = 1.0;
    const Eigen::VectorXd var = a.ldlt().solve(b);
    bool dropped = false;
    for (int k = 0; k < n_terms; ++k) {
      if (active[k] && !(var[k] > 0.0)) {
        active[k] = false;
        dropped = true;
      }
    }
    if (dropped) continue;
    for (int k = 0; k < n_terms; ++k) sigma_rad[k] = active[k] ? std::sqrt(var[k]) : 0.0;
    return;
  }
}

double ResidualCovariance::at(double tau_s) const {
  double u = std::abs(tau_s) / kStep_s;
  const double last = static_cast<double>(table_.size() - 2);
  if (!(u < last)) u = last;  // beyond the table (or not a number): its last value
  const auto i = static_cast<std::size_t>(u);
  const double frac = std::min(u - static_cast<double>(i), 1.0);
  return table_[i] + frac * (table_[i + 1] - table_[i]);
}

namespace {

bool same_layout(const KrigeWeights& k, const double* x, const Vec3* w, int n, const std::array<double, kKrigePoints>& x_at) {
  if (!k.valid || k.n != n || k.x_at != x_at) return false;
  for (int i = 0; i < n; ++i) {
    if (std::abs(x[i] - k.x[i]) > KrigeWeights::kReuseTime_s) return false;
    for (int a = 0; a < 3; ++a)
      if (std::abs(w[i][a] - k.w[i][a]) > KrigeWeights::kReuseWeight * k.w[i][a]) return false;
  }
  return true;
}

// Universal kriging per axis (a Cholesky factor of K, by hand: 20 epochs in a few thousand
// operations, no allocation): K = C + N (the model's covariance of the epochs plus their noise),
// F = (1, x_i) the trend; for a prediction point with covariances c and trend f = (1, x*):
//     μ = (Fᵀ K⁻¹ F)⁻¹ (Fᵀ K⁻¹ c − f),   weights = K⁻¹ (c − F μ),
//     variance = C(0) − cᵀ K⁻¹ c + (Fᵀ K⁻¹ c − f)ᵀ (Fᵀ K⁻¹ F)⁻¹ (Fᵀ K⁻¹ c − f).
// Axes with the same epoch weights (Y and Z of fused epochs) share one factorisation.
bool compute_weights(const ResidualCovariance& cov, const double* x, const Vec3* w, int n,
                     const std::array<double, kKrigePoints>& x_at, KrigeWeights& out) {
  out.valid = false;
  // Columns of the right-hand side: the covariances with the prediction points, the trend (1, x).
  std::array<std::array<double, kKrigeMaxEpochs>, kRhs> rhs;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kKrigePoints; ++k) rhs[k][i] = cov.at(x_at[k] - x[i]);
    rhs[kKrigePoints][i] = 1.0;
    rhs[kKrigePoints + 1][i] = x[i];
  }
  // The Cholesky factor L (row-major, lower; 32 KB of the output thread's prefaulted stack).
  std::array<double, kKrigeMaxEpochs * kKrigeMaxEpochs> l;
  std::array<std::array<double, kKrigeMaxEpochs>, kRhs> solved;  // K⁻¹ · rhs
  // K⁻¹ v in place: L y = v by rows, then Lᵀ x = y by L's rows too (each solved x_i is taken
  // out of the entries above it).
  auto solve = [&](double* v) {
    for (int i = 0; i < n; ++i) {
      double s = v[i];
      const double* row = &l[static_cast<std::size_t>(i) * kKrigeMaxEpochs];
      for (int j = 0; j < i; ++j) s -= row[j] * v[j];
      v[i] = s / row[i];
    }
    for (int i = n - 1; i >= 0; --i) {
      const double* row = &l[static_cast<std::size_t>(i) * kKrigeMaxEpochs];
      v[i] /= row[i];
      for (int j = 0; j < i; ++j) v[j] -= row[j] * v[i];
    }
  };
  auto dot = [n](const std::array<double, kKrigeMaxEpochs>& a, const std::array<double, kKrigeMaxEpochs>& b) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
  };
  Eigen::Matrix2d a_inv = Eigen::Matrix2d::Zero();
  for (int a = 0; a < 3; ++a) {
    bool same = a > 0;
    for (int i = 0; same && i < n; ++i) same = w[i][a] == w[i][a - 1];
    if (!same) {
      for (int i = 0; i < n; ++i) {
        if (!(w[i][a] > 0.0)) return false;
        double* li = &l[static_cast<std::size_t>(i) * kKrigeMaxEpochs];
        for (int j = 0; j <= i; ++j) {
          const double* lj = &l[static_cast<std::size_t>(j) * kKrigeMaxEpochs];
          double s = cov.at(x[i] - x[j]) + (i == j ? 1.0 / w[i][a] : 0.0);
          for (int k = 0; k < j; ++k) s -= li[k] * lj[k];
          if (i == j) {
            if (!(s > 0.0)) return false;
            li[i] = std::sqrt(s);
          } else {
            li[j] = s / lj[j];
          }
        }
      }
      for (int c = 0; c < kRhs; ++c) {
        solved[c] = rhs[c];
        solve(solved[c].data());
      }
      Eigen::Matrix2d ftkf;
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) ftkf(r, c) = dot(rhs[kKrigePoints + r], solved[kKrigePoints + c]);
      if (!(std::abs(ftkf.determinant()) > 0.0)) return false;
      a_inv = ftkf.inverse();
    }
    for (int k = 0; k < kKrigePoints; ++k) {
      const Eigen::Vector2d r = Eigen::Vector2d(dot(rhs[kKrigePoints], solved[k]), dot(rhs[kKrigePoints + 1], solved[k])) -
                                Eigen::Vector2d(1.0, x_at[k]);
      const Eigen::Vector2d mu = a_inv * r;
      auto& wk = out.weight[k][a];
      for (int i = 0; i < n; ++i) wk[i] = solved[k][i] - mu[0] * solved[kKrigePoints][i] - mu[1] * solved[kKrigePoints + 1][i];
      out.variance[k][a] = std::max(0.0, cov.variance() - dot(rhs[k], solved[k]) + r.dot(mu));
    }
  }
  out.n = n;
  out.x_at = x_at;
  for (int i = 0; i < n; ++i) {
    out.x[i] = x[i];
    out.w[i] = w[i];
  }
  out.valid = true;
  return true;
}

}  // namespace

bool krige(const ResidualCovariance& cov, const double* x, const Vec3* y, const Vec3* w, int n,
           const std::array<double, kKrigePoints>& x_at, KrigedPrediction& out, KrigeWeights& weights) {
  if (n > kKrigeMaxEpochs) return false;
  // The oldest epochs beyond the table's span are left out.
  int skip = 0;
  while (skip < n && std::max(std::abs(x_at.front() - x[skip]), std::abs(x_at.back() - x[skip])) > ResidualCovariance::kMaxLag_s) ++skip;
  x += skip;
  y += skip;
  w += skip;
  n -= skip;
  if (n < 3) return false;
  if (!same_layout(weights, x, w, n, x_at) && !compute_weights(cov, x, w, n, x_at, weights)) return false;
  for (int k = 0; k < kKrigePoints; ++k)
    for (int a = 0; a < 3; ++a) {
      double v = 0.0;
      for (int i = 0; i < n; ++i) v += weights.weight[k][a][i] * y[i][a];
      out.value[k][a] = v;
      out.variance[k][a] = weights.variance[k][a];
    }
  return true;
}

}  // namespace orientd
