// SPEC A.1: the relative orientation of the two trackers, Λ = (Q2)⁻¹ ⊗ Q1 = q_st2_from_st1,
// estimated in flight from the first simultaneous pair on.
//
// Λ starts at a prior: the ground value from the config (or a restored or commanded value), with
// a stated 1σ uncertainty per axis (fusion.lambda_ground_sigma_arcsec). Each pair gives
// Λ̃ = Q2⁻¹ ⊗ Q1 and, from the two trackers' accuracies at the current rate, its own 1σ per st1
// axis σp (≈ 2.8″ about the axis both trackers see well, ≈ 20″ about the other two). A sample
// further than the gate from the current Λ is not used (counted). The samples' deviations from
// the prior, δ_k = log(prior⁻¹ ⊗ Λ̃_k), are kept in a window that grows from the first pair up
// to `window_pairs` and then slides. The estimate is the per-axis weighted mean of the prior
// (weight 1/σg²) and the window (weights 1/σp,k²):
//     δ̂ = Σ δ_k/σp,k² / (1/σg² + Σ 1/σp,k²),   Λ = prior ⊗ exp(δ̂).
// So after N pairs an axis is known to about σp/√N, as the data allow, and a ground value far
// outside its uncertainty is forgotten within a few pairs. There is no waiting period: Λ is
// re-estimated after every pair while the window grows, then every `update_every` pairs. A
// candidate further than `accept_rad` from the prior is refused and counted (a corrupted window
// or a wrong ground value, not a drift).
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/estimator_config.hpp"

namespace orientd {

class LambdaEstimator {
 public:
  explicit LambdaEstimator(const FusionConfig& cfg);

  enum class Result { kUsed, kGated, kUpdated, kUpdateRejected };
  // Feeds one simultaneous pair: the gate angle for a single sample, and that sample's 1σ per
  // st1 axis.
  Result add_pair(const Quat& q_inertial_from_st1, const Quat& q_inertial_from_st2, double gate_rad,
                  const Vec3& sample_sigma_st1_rad);

  const Quat& lambda() const { return lambda_; }
  // A new prior (restored state or a command); clears the window. Refused (false) unless a unit
  // quaternion.
  [[nodiscard]] bool set_lambda(const Quat& l);
  bool in_flight() const { return in_flight_; }
  // 1σ of the current Λ per st1 axis: the prior's and the window's information together.
  Vec3 sigma_st1_rad() const { return information_.cwiseSqrt().cwiseInverse(); }

 private:
  struct Sample {
    Vec3 delta_rad;   // log(prior⁻¹ ⊗ Λ̃), st1 axes
    Vec3 weight;      // 1/σp² per axis
  };
  FusionConfig cfg_;
  Quat prior_;
  Quat lambda_;
  bool in_flight_ = false;
  Vec3 information_;  // 1/σ² per axis of lambda_
  std::vector<Sample> ring_;
  std::size_t head_ = 0, size_ = 0;
  int since_update_ = 0;
  int since_recompute_ = 0;
  Vec3 sum_wd_ = Vec3::Zero(), sum_w_ = Vec3::Zero();  // Σ w·δ and Σ w over the window
};

}  // namespace orientd
