// SPEC A.2–A.3: equal-accuracy attitude from a simultaneous pair of tracker attitudes.
//
// Corrections Q̂i = Qi ⊗ F(ξi) must satisfy Q̂2 ⊗ Λ = Q̂1. With B = R(Λ) (maps st1 coordinates to
// st2) and F(α) = Q2⁻¹ ⊗ Q1 ⊗ Λ⁻¹, to first order ξ2 = B·ξ1 + α. Minimising
// ξ1ᵀW1ξ1 + ξ2ᵀW2ξ2 (W = inverse error covariance) sets the gradient
// W1ξ1 + BᵀW2(Bξ1 + α) to zero:  ξ1 = −(W1 + BᵀW2B)⁻¹ BᵀW2 α.
// (The paper prints this without the minus sign; tests/pipeline/pair_fusion_test proves the sign.)
#pragma once

#include "pipeline/quat.hpp"

namespace orientd {

struct FusedAttitude {
  Quat q_inertial_from_st1;
  Vec3 sigma_st1_rad;      // 1σ per st1 axis of the result (from the information matrix)
  double mahalanobis2 = 0; // αᵀ(C2 + B·(C1 + CΛ)·Bᵀ)⁻¹α: pair consistency, ~χ²(3)
};

// sigma1/sigma2: 1σ per axis of each tracker's own frame; lambda_sigma: 1σ of Λ per st1 axis
// (enters the consistency test only: a Λ known to 20″ must not reject every 2″ pair).
FusedAttitude fuse_pair(const Quat& q_inertial_from_st1, const Quat& q_inertial_from_st2,
                        const Quat& lambda_st2_from_st1, const Vec3& sigma1_rad, const Vec3& sigma2_rad,
                        const Vec3& lambda_sigma_st1_rad = Vec3::Zero());

// Tracker 2 alone, expressed as the attitude of the st1 frame: Q1 = Q2 ⊗ Λ; its 1σ per st1 axis.
FusedAttitude single_from_tracker2(const Quat& q_inertial_from_st2, const Quat& lambda_st2_from_st1,
                                   const Vec3& sigma2_rad);

}  // namespace orientd
