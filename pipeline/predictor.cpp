#include "pipeline/predictor.hpp"

#include <algorithm>
#include <cmath>

namespace orientd {

Predictor::Predictor(const PredictorConfig& cfg) : cfg_(cfg) {
  cfg_.m_max = std::clamp(cfg_.m_max, 1, static_cast<int>(ring_.size()) / 2);
  cfg_.m0 = std::clamp(cfg_.m0, 1, cfg_.m_max);
  m0_ = cfg_.m0;
  m_max_ = cfg_.m_max;
}

const Predictor::Entry& Predictor::at(int i) const {
  const int cap = static_cast<int>(ring_.size());
  return ring_[(head_ + cap - size_ + i) % cap];
}

std::optional<Timestamp> Predictor::newest_time() const {
  if (size_ == 0) return std::nullopt;
  return at(size_ - 1).t;
}

void Predictor::keep_newest(int n) { size_ = std::min(size_, n); }

void Predictor::refit() {
  fitted_ = false;
  if (size_ < m0_) return;
  const Quat& newest = at(size_ - 1).q;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (int i = 0; i < size_; ++i) sum += align_hemisphere(at(i).q, newest).coeffs();
  q_c_.coeffs() = sum.normalized();
  t_ref_ = at(size_ - 1).t;
  std::array<double, 64> x{};
  std::array<Vec3, 64> y{}, w{};
  for (int i = 0; i < size_; ++i) {
    x[i] = (at(i).t - t_ref_).to_seconds();
    y[i] = log_rotvec(q_c_.conjugate() * at(i).q);
    w[i] = at(i).sigma.cwiseAbs2().cwiseInverse();
  }
  fit_ = fit_poly3_weighted(x.data(), y.data(), w.data(), static_cast<std::size_t>(size_), cfg_.order);
  fitted_ = true;
  const int dof = size_ - (cfg_.order + 1);
  chi2_reduced_ = Vec3::Ones();
  excess_variance_ = Vec3::Zero();
  if (dof >= 2) {
    Vec3 chi2 = Vec3::Zero(), sum_w = Vec3::Zero();
    for (int i = 0; i < size_; ++i) {
      chi2 += (y[i] - fit_.poly.eval(x[i])).cwiseAbs2().cwiseProduct(w[i]);
      sum_w += w[i];
    }
    chi2_reduced_ = chi2 / dof;
    const Vec3 mean_variance = Vec3::Constant(static_cast<double>(size_)).cwiseQuotient(sum_w);
    excess_variance_ = (chi2_reduced_ - Vec3::Ones()).cwiseMax(0.0).cwiseProduct(mean_variance);
  }
}

Vec3 Predictor::stated_variance_at(Timestamp t) const {
  return fit_variance_at(t).cwiseProduct(chi2_reduced_.cwiseMax(1.0)) + excess_variance_;
}

Vec3 Predictor::fit_variance_at(Timestamp t) const {
  if (!fitted_) return Vec3::Zero();
  return fit_.variance_at((t - t_ref_).to_seconds());
}

bool Predictor::same_motion(const Fit& f, Timestamp t, const Quat& q, const Vec3& threshold) {
  const Vec3 alpha = log_rotvec(f.q_c.conjugate() * q);
  const Vec3 fit = f.poly.eval((t - f.t_ref).to_seconds());
  return ((alpha - fit).cwiseAbs().array() < threshold.array()).all();
}

Predictor::AddResult Predictor::add(Timestamp t, const Quat& q, const Vec3& threshold, const Vec3& sigma) {
  AddResult result = AddResult::kBuilding;
  if (size_ > 0 && t - at(size_ - 1).t > cfg_.max_epoch_gap) {
    size_ = 0;
    paused_ = false;
    before_cut_.reset();
    result = AddResult::kRestarted;
  }
  if (before_cut_) {
    // The first epoch after a cut: if it still follows the fit from before the cut, the motion
    // did not change (the cut was noise, an outlier or the gyro); the window comes back whole.
    const Fit before = *before_cut_;
    before_cut_.reset();
    if (same_motion(before, t, q, threshold)) {
      size_ = before.size;
      paused_ = false;
      ring_[head_] = Entry{t, q, sigma};
      head_ = (head_ + 1) % static_cast<int>(ring_.size());
      size_ = std::min(size_ + 1, m_max_);
      refit();
      return AddResult::kRestored;
    }
  }
  if (fitted_ && size_ >= m0_) {
    if (same_motion(Fit{q_c_, t_ref_, fit_.poly, size_}, t, q, threshold)) {
      result = AddResult::kAccepted;
      paused_ = false;
    } else {
      if (!paused_) before_cut_ = Fit{q_c_, t_ref_, fit_.poly, size_};
      keep_newest(m0_ - 1);
      paused_ = true;
      result = AddResult::kCut;
    }
  }
  ring_[head_] = Entry{t, q, sigma};
  head_ = (head_ + 1) % static_cast<int>(ring_.size());
  size_ = std::min(size_ + 1, m_max_);
  refit();
  return result;
}

void Predictor::set_epochs_per_tick(int n) {
  n = std::clamp(n, 1, 2);
  m0_ = cfg_.m0 * n;
  m_max_ = cfg_.m_max * n;
  size_ = std::min(size_, m_max_);
}

void Predictor::cut() {
  if (!paused_ && fitted_) before_cut_ = Fit{q_c_, t_ref_, fit_.poly, size_};
  keep_newest(m0_);
  paused_ = true;
  refit();
}

std::optional<Quat> Predictor::fit_at(Timestamp t) const {
  if (!fitted_ || paused_ || size_ < m0_) return std::nullopt;
  return (q_c_ * exp_rotvec(fit_.poly.eval((t - t_ref_).to_seconds()))).normalized();
}

bool Predictor::follows(Timestamp t, const Quat& q, const Vec3& threshold) const {
  return fitted_ && same_motion(Fit{q_c_, t_ref_, fit_.poly, size_}, t, q, threshold);
}

std::optional<Quat> Predictor::predict(Timestamp t) const {
  if (t - t_ref_ > cfg_.max_horizon) return std::nullopt;
  return fit_at(t);
}

bool Predictor::agrees(const Quat& predicted, const Quat& gyro_attitude, const Vec3& agree_rad) const {
  // In centred coordinates, as the paper: α̃ − α(t) per axis.
  const Vec3 a_pred = log_rotvec(q_c_.conjugate() * predicted);
  const Vec3 a_gyro = log_rotvec(q_c_.conjugate() * gyro_attitude);
  return ((a_gyro - a_pred).cwiseAbs().array() < agree_rad.array()).all();
}

}  // namespace orientd
