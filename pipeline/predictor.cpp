#include "pipeline/predictor.hpp"

#include <algorithm>
#include <cmath>

namespace orientd {

Predictor::Predictor(const PredictorConfig& cfg) : cfg_(cfg) {
  cfg_.m_max = std::clamp(cfg_.m_max, 1, static_cast<int>(ring_.size()) / 2);
  cfg_.m0 = std::clamp(cfg_.m0, 1, cfg_.m_max);
  cfg_.window_score_epochs = std::max(cfg_.window_score_epochs, 2);
  win_margin_ = 1.0 - std::sqrt(2.0 / (2.0 * cfg_.window_score_epochs - 1.0));
  m0_ = cfg_.m0;
  m_max_ = cfg_.m_max;
  cand_[0].length = 0;  // the whole window
  const int shortest = cfg_.shortest_window;
  if (shortest > cfg_.order && shortest < cfg_.m_max) {
    const int mid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(shortest * cfg_.m_max))));
    if (mid > shortest && mid < cfg_.m_max) cand_[n_cand_++].length = mid;
    if (cfg_.residual_rms_rad > 0.0) {
      residual_.emplace(cfg_.residual_rms_rad, cfg_.residual_band_hz);
      cand_[n_cand_++].kriged = true;
    }
    cand_[n_cand_++].length = shortest;
  }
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
  for (int c = 0; c < n_cand_; ++c) fit_candidate(cand_[c], x.data(), y.data(), w.data());
  fitted_ = true;
  select();
}

// The epochs a candidate's fit uses now: its newest `length` (all for 0).
int Predictor::span(const Candidate& c) const {
  return c.length == 0 || c.kriged ? size_ : std::min(size_, c.length * epochs_per_tick_);
}

// The fit over the candidate's span, with its scatter about those epochs.
void Predictor::fit_candidate(Candidate& c, const double* x, const Vec3* y, const Vec3* w) {
  if (c.kriged) {
    krige_candidate(c, x, y, w);
    return;
  }
  const int n = span(c);
  c.valid = c.length == 0 || (n < size_ && n > cfg_.order);
  c.chi2_reduced = Vec3::Ones();
  c.excess_variance = Vec3::Zero();
  if (!c.valid) return;
  const int off = size_ - n;
  c.fit = fit_poly3_weighted(x + off, y + off, w + off, static_cast<std::size_t>(n), cfg_.order);
  const int dof = n - (cfg_.order + 1);
  if (dof >= 2) {
    Vec3 chi2 = Vec3::Zero(), sum_w = Vec3::Zero();
    for (int i = off; i < size_; ++i) {
      chi2 += (y[i] - c.fit.poly.eval(x[i])).cwiseAbs2().cwiseProduct(w[i]);
      sum_w += w[i];
    }
    c.chi2_reduced = chi2 / dof;
    const Vec3 mean_variance = Vec3::Constant(static_cast<double>(n)).cwiseQuotient(sum_w);
    c.excess_variance = (c.chi2_reduced - Vec3::Ones()).cwiseMax(0.0).cwiseProduct(mean_variance);
  }
}

// Each fit's miss of the new epoch (before it joins), clipped at ξ, into its mean.
void Predictor::score(Timestamp t, const Quat& q, const Vec3& threshold) {
  if (!fitted_ || n_cand_ == 1) return;
  const Vec3 alpha = log_rotvec(q_c_.conjugate() * q);
  const double x = (t - t_ref_).to_seconds();
  for (int c = 0; c < n_cand_; ++c) {
    Candidate& cd = cand_[c];
    if (!cd.valid) continue;
    const Vec3 miss2 = (alpha - cd.fit.poly.eval(x)).cwiseAbs().cwiseMin(threshold).cwiseAbs2();
    // The plain mean until there are window_score_epochs misses, then the exponential one: the
    // first misses weigh no more than later ones.
    const double k = 1.0 / std::min(cd.scored + 1, cfg_.window_score_epochs);
    cd.score = (1.0 - k) * cd.score + k * miss2;
    ++cd.scored;
  }
}

// The residual model's prediction as a quadratic through its values at 1, 2 and 3 s, and its
// variance as the quadratic through the model's errors there (normal_inv's top row and column:
// φᵀNφ = N00 + 2·N01·x + 2·N02·x²). Fewer than kMinEpochs epochs (a window rebuilding after a
// cut): not valid; epochs older than the model's table are left out (krige()).
void Predictor::krige_candidate(Candidate& c, const double* x, const Vec3* y, const Vec3* w) {
  constexpr int kMinEpochs = 6;
  constexpr std::array<double, kKrigePoints> kAt{1.0, 2.0, 3.0};
  c.chi2_reduced = Vec3::Ones();  // the model states its own error: no scatter factor on top
  c.excess_variance = Vec3::Zero();
  KrigedPrediction p;
  c.valid = size_ >= kMinEpochs && residual_ && krige(*residual_, x, y, w, size_, kAt, p, krige_weights_);
  if (!c.valid) return;
  // Through (1, v0), (2, v1), (3, v2): second difference, then slope and value.
  auto through = [](double v0, double v1, double v2, double& a0, double& a1, double& a2) {
    a2 = 0.5 * (v0 - 2.0 * v1 + v2);
    a1 = (v1 - v0) - 3.0 * a2;
    a0 = v0 - a1 - a2;
  };
  c.fit.poly.order = 2;
  for (int a = 0; a < 3; ++a) {
    double a0, a1, a2;
    through(p.value[0][a], p.value[1][a], p.value[2][a], a0, a1, a2);
    c.fit.poly.c[0][a] = a0;
    c.fit.poly.c[1][a] = a1;
    c.fit.poly.c[2][a] = a2;
    through(p.variance[0][a], p.variance[1][a], p.variance[2][a], a0, a1, a2);
    Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
    n(0, 0) = a0;
    n(0, 1) = n(1, 0) = 0.5 * a1;
    n(0, 2) = n(2, 0) = 0.5 * a2;
    c.fit.normal_inv[a] = n;
  }
}

// Per axis the valid fit with the lowest score (the whole window until it and the others have
// been scored on window_score_epochs epochs), and the composite polynomial of those. A shorter
// fit must beat the longer by the score's own scatter: an exponential mean over N epochs
// averages about 2N − 1 squared misses, so its relative 1σ is √(2 / (2N − 1)) (0.23 for N = 20).
// Without that margin smooth motion hands the prediction to a short fit on a lucky streak and
// pays its noise (orbital flight, 5 seeds: 1.24 / 1.79 / 2.03″ instead of the whole window's
// 1.18 / 1.69 / 1.95″).
void Predictor::select() {
  const int min_scored = cfg_.window_score_epochs;
  const bool whole_scored = cand_[0].scored >= min_scored;
  poly_ = Poly3{};
  for (int a = 0; a < 3; ++a) {
    int best = 0;
    for (int c = 1; c < n_cand_ && whole_scored; ++c) {
      const Candidate& cd = cand_[c];
      if (cd.valid && cd.scored >= min_scored && cd.score[a] < win_margin_ * cand_[best].score[a]) best = c;
    }
    chosen_[a] = best;
    const Candidate& b = cand_[best];
    poly_.order = std::max(poly_.order, b.fit.poly.order);
    for (int r = 0; r < 3; ++r) poly_.c[r][a] = b.fit.poly.c[r][a];
    chi2_reduced_[a] = b.chi2_reduced[a];
    excess_variance_[a] = b.excess_variance[a];
  }
}

std::array<int, 3> Predictor::effective_window() const {
  return {span(cand_[chosen_[0]]), span(cand_[chosen_[1]]), span(cand_[chosen_[2]])};
}

Vec3 Predictor::stated_variance_at(Timestamp t) const {
  return fit_variance_at(t).cwiseProduct(chi2_reduced_.cwiseMax(1.0)) + excess_variance_;
}

Vec3 Predictor::fit_variance_at(Timestamp t) const {
  if (!fitted_) return Vec3::Zero();
  const double x = (t - t_ref_).to_seconds();
  Vec3 v;
  for (int a = 0; a < 3; ++a) v[a] = cand_[chosen_[a]].fit.variance_at(x)[a];
  return v.cwiseMax(0.0);  // the residual model's quadratic could dip below 0 far from 1–3 s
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
    for (auto& c : cand_) c.scored = 0;
    result = AddResult::kRestarted;
  }
  score(t, q, threshold);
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
    if (same_motion(current(), t, q, threshold)) {
      result = AddResult::kAccepted;
      paused_ = false;
    } else {
      if (!paused_) before_cut_ = current();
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
  epochs_per_tick_ = n;
  m0_ = cfg_.m0 * n;
  m_max_ = cfg_.m_max * n;
  size_ = std::min(size_, m_max_);
}

void Predictor::cut() {
  if (!paused_ && fitted_) before_cut_ = current();
  keep_newest(m0_);
  paused_ = true;
  refit();
}

std::optional<Quat> Predictor::fit_at(Timestamp t) const {
  if (!fitted_ || paused_ || size_ < m0_) return std::nullopt;
  return (q_c_ * exp_rotvec(poly_.eval((t - t_ref_).to_seconds()))).normalized();
}

bool Predictor::follows(Timestamp t, const Quat& q, const Vec3& threshold) const {
  return fitted_ && same_motion(current(), t, q, threshold);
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
