#include "sim/prediction_floor.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <utility>

#include "pipeline/quat.hpp"
#include "pipeline/residual_model.hpp"
#include "sim/tracker_model.hpp"

namespace orientd::sim {

namespace {

constexpr int kSpectrumPoints = 3000;
// The mean's prior variance (arcsec², arcsec²/s²): large, so the weights sum to one and carry no
// bias from the orbit's pointing or rate (kriging with a linear mean).
constexpr double kMeanPrior = 1e6;

// An observation as point values: Σ c_k·x(t_k) (an epoch: one term; a rate-sensor mean over
// [e − 1, e]: x(e) − x(e − 1)).
struct Functional {
  std::array<double, 2> c{}, t{};
  int terms = 0;
  double constant() const { return terms == 1 ? c[0] : c[0] + c[1]; }  // its response to x = 1
  double trend() const { return terms == 1 ? c[0] * t[0] : c[0] * t[0] + c[1] * t[1]; }  // to x = t
};

double cov(const ResidualSpectrum& sp, const Functional& a, const Functional& b) {
  double s = 0.0;
  for (int i = 0; i < a.terms; ++i)
    for (int j = 0; j < b.terms; ++j) s += a.c[i] * b.c[j] * sp.cov(a.t[i] - b.t[j], 0);
  return s;
}
// Cov(x(h), b) and Cov(ẋ(h), b).
double cov_at(const ResidualSpectrum& sp, double h, const Functional& b, int order) {
  double s = 0.0;
  for (int j = 0; j < b.terms; ++j) s += b.c[j] * sp.cov(h - b.t[j], order);
  return s;
}

struct Observations {
  std::vector<Functional> f;
  int n_epochs = 0;
};
Observations layout(double h, int n_epochs, double gyro_1s_arcsec_s) {
  Observations o;
  o.n_epochs = n_epochs;
  for (int i = 0; i < n_epochs; ++i) o.f.push_back({{1.0, 0.0}, {-static_cast<double>(i), 0.0}, 1});
  if (gyro_1s_arcsec_s > 0.0)
    for (int i = 0; i < n_epochs; ++i) {
      const double end = h - static_cast<double>(i);
      o.f.push_back({{1.0, -1.0}, {end, end - 1.0}, 2});
    }
  return o;
}

// Covariance of the observations under `signal` plus their noise.
Eigen::MatrixXd observation_cov(const ResidualSpectrum& signal, const Observations& o, const FloorAxis& ax, double gyro_1s_arcsec_s) {
  const ResidualSpectrum lf(1.0 / 600.0, 1.0 / 60.0, ax.lf_arcsec, 0.0);
  const auto n = static_cast<int>(o.f.size());
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double v = cov(signal, o.f[i], o.f[j]);
      if (i < o.n_epochs && j < o.n_epochs) v += cov(lf, o.f[i], o.f[j]);
      if (i == j) v += i < o.n_epochs ? ax.white_arcsec * ax.white_arcsec : gyro_1s_arcsec_s * gyro_1s_arcsec_s;
      c(i, j) = v;
    }
  return c;
}

}  // namespace

ResidualSpectrum::ResidualSpectrum(double lo_hz, double hi_hz, double rms_arcsec, double rolloff) {
  const double top = rolloff > 0.0 ? kResidualTopFactor * hi_hz : hi_hz;
  const double l0 = std::log(lo_hz), l1 = std::log(top);
  double total = 0.0;
  for (int i = 0; i < kSpectrumPoints; ++i) {
    const double f = std::exp(l0 + (i + 0.5) * (l1 - l0) / kSpectrumPoints);
    const double p = residual_power_per_log_hz(f, hi_hz, rolloff);
    w_rad_s_.push_back(2.0 * kPi * f);
    var_.push_back(p);
    total += p;
  }
  for (double& v : var_) v *= rms_arcsec * rms_arcsec / total;
}

double ResidualSpectrum::cov(double tau_s, int order) const {
  double s = 0.0;
  for (std::size_t i = 0; i < var_.size(); ++i) {
    const double w = w_rad_s_[i];
    s += order == 0 ? var_[i] * std::cos(w * tau_s) : order == 1 ? -var_[i] * w * std::sin(w * tau_s) : var_[i] * w * w * std::cos(w * tau_s);
  }
  return s;
}

std::array<FloorAxis, 3> fused_floor_axes(const ScenarioSpec& s) {
  const Mat3 r1 = s.tracker_sigma_arcsec.cwiseProduct(s.tracker_sigma_arcsec).asDiagonal();
  const Mat3 rot = q_st1_from_st2(s.boresight_angle_deg).toRotationMatrix();
  const Mat3 r2 = rot * r1 * rot.transpose();
  const Mat3 p = (r1.inverse() + r2.inverse()).inverse();
  const Mat3 w1 = p * r1.inverse(), w2 = p * r2.inverse();
  const Mat3 lf = s.tracker_lf_sigma_arcsec * s.tracker_lf_sigma_arcsec * (w1 * w1.transpose() + w2 * w2.transpose());
  std::array<FloorAxis, 3> a{};
  for (int i = 0; i < 3; ++i) a[i] = {std::sqrt(p(i, i)), std::sqrt(lf(i, i))};
  return a;
}

FloorWeights floor_weights(const ResidualSpectrum& design, const FloorAxis& ax, double h_s, int n_epochs, double gyro_1s_arcsec_s) {
  const Observations o = layout(h_s, n_epochs, gyro_1s_arcsec_s);
  const auto n = static_cast<int>(o.f.size());
  Eigen::MatrixXd c = observation_cov(design, o, ax, gyro_1s_arcsec_s);
  Eigen::VectorXd ca(n), cr(n);
  for (int i = 0; i < n; ++i) {
    // x(h) responds to the mean as 1 + h·trend, ẋ(h) as the trend alone.
    ca(i) = cov_at(design, h_s, o.f[i], 0) + kMeanPrior * (o.f[i].constant() + h_s * o.f[i].trend());
    cr(i) = cov_at(design, h_s, o.f[i], 1) + kMeanPrior * o.f[i].trend();
    for (int j = 0; j < n; ++j)
      c(i, j) += kMeanPrior * (o.f[i].constant() * o.f[j].constant() + o.f[i].trend() * o.f[j].trend());
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(c);
  return {ldlt.solve(ca), ldlt.solve(cr)};
}

namespace {

// The squared errors of the weights (over the epochs, then the rate-sensor means) for x(h) and
// ẋ(h) under `truth`: Var(target) − 2 wᵀc + wᵀ C w (the mean cancels: the weights are unbiased).
std::pair<double, double> weights_mse(const ResidualSpectrum& truth, const FloorAxis& ax, double h, int n_epochs,
                                      double gyro_1s_arcsec_s, const FloorWeights& w) {
  const Observations o = layout(h, n_epochs, gyro_1s_arcsec_s);
  const auto n = static_cast<int>(o.f.size());
  const Eigen::MatrixXd c = observation_cov(truth, o, ax, gyro_1s_arcsec_s);
  Eigen::VectorXd ca(n), cr(n);
  for (int i = 0; i < n; ++i) {
    ca(i) = cov_at(truth, h, o.f[i], 0);
    cr(i) = cov_at(truth, h, o.f[i], 1);
  }
  return {truth.cov(0.0, 0) - 2.0 * w.attitude.dot(ca) + w.attitude.dot(c * w.attitude),
          truth.cov(0.0, 2) - 2.0 * w.rate.dot(cr) + w.rate.dot(c * w.rate)};
}

}  // namespace

Floor prediction_floor(const ResidualSpectrum& design, const ResidualSpectrum& truth, const FloorAxis& ax,
                       const std::vector<double>& horizons_s, int n_epochs, double gyro_1s_arcsec_s) {
  double mse_a = 0.0, mse_r = 0.0;
  for (double h : horizons_s) {
    const auto [a, r] = weights_mse(truth, ax, h, n_epochs, gyro_1s_arcsec_s, floor_weights(design, ax, h, n_epochs, gyro_1s_arcsec_s));
    mse_a += a;
    mse_r += r;
  }
  const double k = static_cast<double>(horizons_s.size());
  return {std::sqrt(mse_a / k), std::sqrt(mse_r / k)};
}

Floor line_fit_error(const ResidualSpectrum& truth, const FloorAxis& ax, const std::vector<double>& horizons_s, int n_epochs) {
  // Epochs at t_i = −i: the line's value at h is Σ (1/n + (h − t̄)(t_i − t̄)/S) z_i, its slope
  // Σ (t_i − t̄)/S z_i.
  const double n = n_epochs, t_mean = -(n - 1.0) / 2.0;
  double s = 0.0;
  for (int i = 0; i < n_epochs; ++i) s += (-i - t_mean) * (-i - t_mean);
  double mse_a = 0.0, mse_r = 0.0;
  for (double h : horizons_s) {
    FloorWeights w{Eigen::VectorXd(n_epochs), Eigen::VectorXd(n_epochs)};
    for (int i = 0; i < n_epochs; ++i) {
      w.attitude(i) = 1.0 / n + (h - t_mean) * (-i - t_mean) / s;
      w.rate(i) = (-i - t_mean) / s;
    }
    const auto [a, r] = weights_mse(truth, ax, h, n_epochs, 0.0, w);
    mse_a += a;
    mse_r += r;
  }
  const double k = static_cast<double>(horizons_s.size());
  return {std::sqrt(mse_a / k), std::sqrt(mse_r / k)};
}

Vec3 realised_residual_rate_rms(int seeds, double duration_s, double residual_arcsec) {
  Vec3 sq = Vec3::Zero();
  for (int seed = 1; seed <= seeds; ++seed) {
    ScenarioSpec s;
    s.motion = "orbital_jitter";
    s.duration_s = duration_s;
    s.seed = static_cast<std::uint64_t>(seed);
    s.control_residual_arcsec = residual_arcsec;
    s.jitter = false;  // the residual alone (no 0.03 and 1.7 Hz jitter)
    const ScenarioData d = generate(s);
    Vec3 mean = Vec3::Zero();
    for (const auto& t : d.truth) mean += t.omega_body_rad_s;
    mean /= static_cast<double>(d.truth.size());
    Vec3 run = Vec3::Zero();
    for (const auto& t : d.truth) run += ((t.omega_body_rad_s - mean) * kArcsecPerRad).cwiseAbs2();
    sq += run / static_cast<double>(d.truth.size());
  }
  return (sq / seeds).cwiseSqrt();
}

}  // namespace orientd::sim
