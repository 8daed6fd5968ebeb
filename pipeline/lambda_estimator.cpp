#include "pipeline/lambda_estimator.hpp"

namespace orientd {

LambdaEstimator::LambdaEstimator(const FusionConfig& cfg)
    : cfg_(cfg), lambda_(cfg.lambda_ground.normalized()), ring_(static_cast<std::size_t>(cfg.lambda_window_pairs)) {}

bool LambdaEstimator::set_lambda(const Quat& l) {
  if (!is_unit_quaternion(l, 1e-6)) return false;
  lambda_ = l.normalized();
  size_ = 0;
  head_ = 0;
  since_update_ = 0;
  return true;
}

LambdaEstimator::Result LambdaEstimator::add_pair(const Quat& q1, const Quat& q2, double gate_rad) {
  Quat sample = q2.conjugate() * q1;
  sample.normalize();
  sample = align_hemisphere(sample, lambda_);
  if (angle_between(sample, lambda_) > gate_rad) return Result::kGated;
  ring_[head_] = sample;
  head_ = (head_ + 1) % ring_.size();
  if (size_ < ring_.size()) ++size_;
  if (++since_update_ < cfg_.lambda_update_every || static_cast<int>(size_) < cfg_.lambda_min_pairs)
    return Result::kUsed;
  since_update_ = 0;
  // Recomputed from the window each time (no running sum to drift).
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < size_; ++i) sum += align_hemisphere(ring_[i], lambda_).coeffs();
  Quat candidate;
  candidate.coeffs() = sum.normalized();
  if (angle_between(candidate, lambda_) > cfg_.lambda_accept_rad) return Result::kUpdateRejected;
  lambda_ = candidate;
  in_flight_ = true;
  return Result::kUpdated;
}

}  // namespace orientd
