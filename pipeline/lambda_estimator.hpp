// SPEC A.1: the relative orientation of the two trackers, Λ = (Q2)⁻¹ ⊗ Q1 = q_st2_from_st1,
// re-estimated in flight over a sliding window of recent simultaneous pairs.
//
// Λ starts at the ground value. Each pair gives Λ̃ = Q2⁻¹ ⊗ Q1; one further than the gate from
// the current Λ is not used (counted). Every `update_every` pairs, once `min_pairs` are in the
// window, the candidate Λ = normalised mean of the window (signs aligned to the current Λ) is
// accepted if within `accept_rad` of the current Λ, else rejected and counted.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/estimator_config.hpp"

namespace orientd {

class LambdaEstimator {
 public:
  explicit LambdaEstimator(const FusionConfig& cfg);

  enum class Result { kUsed, kGated, kUpdated, kUpdateRejected };
  // Feed one pair's Λ̃, with the gate angle for a single sample.
  Result add_pair(const Quat& q_inertial_from_st1, const Quat& q_inertial_from_st2, double gate_rad);

  const Quat& lambda() const { return lambda_; }
  // e.g. restored state or a command; clears the window. Refused (false) unless a unit quaternion.
  [[nodiscard]] bool set_lambda(const Quat& l);
  bool in_flight() const { return in_flight_; }

 private:
  FusionConfig cfg_;
  Quat lambda_;
  bool in_flight_ = false;
  std::vector<Quat> ring_;
  std::size_t head_ = 0, size_ = 0;
  int since_update_ = 0;
};

}  // namespace orientd
