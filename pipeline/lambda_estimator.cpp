#include "pipeline/lambda_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace orientd {

namespace {
// The variance of a median of K normal samples, over the mean's (large K).
constexpr double kMedianVarianceFactor = 1.5707963267948966;
}  // namespace

LambdaEstimator::LambdaEstimator(const FusionConfig& cfg, double slow_sigma_rad)
    : cfg_(cfg),
      configured_slow_var_(slow_sigma_rad * slow_sigma_rad),
      anchor_(cfg.lambda_ground.normalized()),
      prior_(anchor_),
      lambda_(prior_),
      information_(Vec3::Constant(1.0 / (cfg.lambda_ground_sigma_rad * cfg.lambda_ground_sigma_rad))),
      ring_(static_cast<std::size_t>(cfg.lambda_window_pairs)),
      recent_(static_cast<std::size_t>(std::max(cfg.lambda_step_pairs, 1))),
      scratch_(recent_.size()) {}

Vec3 LambdaEstimator::sample_sigma(const Vec3& sigma, double extra_var) const {
  const Mat3 st1_from_st2 = lambda_.toRotationMatrix().transpose();
  return (sigma.cwiseAbs2() + st1_from_st2.cwiseAbs2() * sigma.cwiseAbs2() + Vec3::Constant(extra_var)).cwiseSqrt();
}

void LambdaEstimator::clear_window() {
  information_ = Vec3::Constant(1.0 / (cfg_.lambda_ground_sigma_rad * cfg_.lambda_ground_sigma_rad));
  sum_wd_ = sum_w_ = Vec3::Zero();
  since_recompute_ = 0;
  size_ = 0;
  head_ = 0;
  since_update_ = 0;
  recent_size_ = 0;
  recent_head_ = 0;
}

bool LambdaEstimator::set_lambda(const Quat& l) {
  if (!is_unit_quaternion(l, 1e-6)) return false;
  anchor_ = prior_ = lambda_ = l.normalized();
  clear_window();
  return true;
}

LambdaEstimator::Result LambdaEstimator::step_test() {
  const std::size_t k = recent_.size();
  if (recent_size_ < k) return Result::kUsed;
  // The recent samples are deviations from prior_; the current Λ is prior_ ⊗ exp(δ̂).
  const Vec3 current = log_rotvec(prior_.conjugate() * lambda_);
  Vec3 median = Vec3::Zero(), var = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    double mean_var = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      scratch_[i] = recent_[i].delta_rad[a];
      mean_var += 1.0 / recent_[i].weight[a];
    }
    const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(k / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.end());
    median[a] = *mid;
    var[a] = kMedianVarianceFactor * mean_var / static_cast<double>(k * k) + 1.0 / information_[a] + 2.0 * slow_var_rad2();
  }
  const Vec3 off = median - current;
  const double chi2 = off.cwiseAbs2().cwiseQuotient(var).sum();
  if (chi2 <= cfg_.lambda_step_chi2) {  // not a step: the median's departure measures the slow error
    measure_slow(off, var - Vec3::Constant(2.0 * slow_var_rad2()));
    return Result::kUsed;
  }
  const Quat stepped = (prior_ * exp_rotvec(median)).normalized();
  if (angle_between(stepped, anchor_) > cfg_.lambda_accept_rad) return Result::kUpdateRejected;
  prior_ = lambda_ = stepped;
  clear_window();
  in_flight_ = true;
  return Result::kStep;
}

// One step-test median's departure `off` from Λ, less its white variance (the median's and Λ's),
// estimates twice the slow variance on each axis; the axes are combined by inverse variance (the
// axis both trackers see well carries nearly all of it: about the two others one median is ±5″
// of white scatter against the slow error's 1.4″), then averaged over the newest pairs.
void LambdaEstimator::measure_slow(const Vec3& off, const Vec3& white_var) {
  const Vec3 w = (white_var + Vec3::Constant(2.0 * configured_slow_var_)).cwiseAbs2().cwiseInverse();
  const double twice_slow_var = w.cwiseProduct(off.cwiseAbs2() - white_var).sum() / w.sum();
  if (!std::isfinite(twice_slow_var)) return;  // one bad median must not end the measurement
  slow_pairs_ = std::min(slow_pairs_ + 1, kSlowMemoryPairs);
  twice_slow_var_mean_ += (twice_slow_var - twice_slow_var_mean_) / slow_pairs_;
}

std::optional<double> LambdaEstimator::measured_slow_sigma_rad() const {
  if (slow_pairs_ < kSlowFirstPairs) return std::nullopt;
  return std::sqrt(std::max(0.0, 0.5 * twice_slow_var_mean_));
}

LambdaEstimator::Sample LambdaEstimator::observe(const Quat& q1, const Quat& q2, const Vec3& sample_sigma,
                                                 double shared, Quat& sample) {
  sample = q2.conjugate() * q1;
  sample.normalize();
  sample = align_hemisphere(sample, lambda_);
  const Sample added{log_rotvec(prior_.conjugate() * sample), sample_sigma.cwiseProduct(sample_sigma).cwiseInverse()};
  recent_[recent_head_] = Sample{added.delta_rad, added.weight / shared};
  recent_head_ = (recent_head_ + 1) % recent_.size();
  recent_size_ = std::min(recent_size_ + 1, recent_.size());
  return added;
}

LambdaEstimator::Result LambdaEstimator::add_rejected_pair(const Quat& q1, const Quat& q2, const Vec3& sample_sigma) {
  Quat sample;
  observe(q1, q2, sample_sigma, 1.0, sample);
  const Result step = step_test();
  return step == Result::kUsed ? Result::kGated : step;
}

LambdaEstimator::Result LambdaEstimator::add_pair(const Quat& q1, const Quat& q2, double gate_rad,
                                                  const Vec3& sample_sigma, double shared) {
  Quat sample;
  const Sample added = observe(q1, q2, sample_sigma, shared, sample);
  if (const Result step = step_test(); step != Result::kUsed) return step;
  if (angle_between(sample, lambda_) > gate_rad) return Result::kGated;
  const bool growing = size_ < ring_.size();
  if (!growing) {  // the oldest leaves the window
    sum_wd_ -= ring_[head_].weight.cwiseProduct(ring_[head_].delta_rad);
    sum_w_ -= ring_[head_].weight;
  }
  ring_[head_] = added;
  head_ = (head_ + 1) % ring_.size();
  if (growing) ++size_;
  sum_wd_ += added.weight.cwiseProduct(added.delta_rad);
  sum_w_ += added.weight;
  // Running sums keep each pair O(1) on the output thread; recomputed from the window now and
  // then so rounding cannot accumulate.
  if (++since_recompute_ >= static_cast<int>(ring_.size())) {
    since_recompute_ = 0;
    sum_wd_ = sum_w_ = Vec3::Zero();
    for (std::size_t i = 0; i < size_; ++i) {
      sum_wd_ += ring_[i].weight.cwiseProduct(ring_[i].delta_rad);
      sum_w_ += ring_[i].weight;
    }
  }
  if (!growing && ++since_update_ < cfg_.lambda_update_every) return Result::kUsed;
  since_update_ = 0;
  const double prior_weight = 1.0 / (cfg_.lambda_ground_sigma_rad * cfg_.lambda_ground_sigma_rad);
  const Vec3 num = sum_wd_;
  const Vec3 den = sum_w_ + Vec3::Constant(prior_weight);
  const Vec3 delta = num.cwiseQuotient(den);
  const Quat candidate = (prior_ * exp_rotvec(delta)).normalized();
  if (angle_between(candidate, anchor_) > cfg_.lambda_accept_rad) return Result::kUpdateRejected;
  lambda_ = candidate;
  information_ = den;
  in_flight_ = true;
  return Result::kUpdated;
}

}  // namespace orientd
