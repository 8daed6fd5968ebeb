#include "pipeline/lambda_estimator.hpp"

namespace orientd {

LambdaEstimator::LambdaEstimator(const FusionConfig& cfg)
    : cfg_(cfg),
      prior_(cfg.lambda_ground.normalized()),
      lambda_(prior_),
      information_(Vec3::Constant(1.0 / (cfg.lambda_ground_sigma_rad * cfg.lambda_ground_sigma_rad))),
      ring_(static_cast<std::size_t>(cfg.lambda_window_pairs)) {}

bool LambdaEstimator::set_lambda(const Quat& l) {
  if (!is_unit_quaternion(l, 1e-6)) return false;
  prior_ = l.normalized();
  lambda_ = prior_;
  information_ = Vec3::Constant(1.0 / (cfg_.lambda_ground_sigma_rad * cfg_.lambda_ground_sigma_rad));
  sum_wd_ = sum_w_ = Vec3::Zero();
  since_recompute_ = 0;
  size_ = 0;
  head_ = 0;
  since_update_ = 0;
  return true;
}

LambdaEstimator::Result LambdaEstimator::add_pair(const Quat& q1, const Quat& q2, double gate_rad,
                                                  const Vec3& sample_sigma) {
  Quat sample = q2.conjugate() * q1;
  sample.normalize();
  sample = align_hemisphere(sample, lambda_);
  if (angle_between(sample, lambda_) > gate_rad) return Result::kGated;
  const Sample added{log_rotvec(prior_.conjugate() * sample), sample_sigma.cwiseProduct(sample_sigma).cwiseInverse()};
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
  if (delta.norm() > cfg_.lambda_accept_rad) return Result::kUpdateRejected;
  lambda_ = (prior_ * exp_rotvec(delta)).normalized();
  information_ = den;
  in_flight_ = true;
  return Result::kUpdated;
}

}  // namespace orientd
