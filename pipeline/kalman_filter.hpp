// The error-state (multiplicative) Kalman filter behind `estimator.kind = "kalman"`: the math
// only, no buffering or timing policy (pipeline/kalman_estimator.hpp owns those).
//
// Nominal state: the attitude q_inertial_from_ref, the body rate ω and angular acceleration α
// (reference frame), and per rate sensor i its offset b_i (rad/s, a random walk), the correlated
// part of its noise g_i (first-order Gauss–Markov, the long-T floor of Table 1) and its relative
// scale-factor error s_i. The error state is 18-dimensional:
//     δθ (q = q̂ ⊗ exp(δθ)), δω, δα, δb, δg, δs.
// Motion model: α is a first-order Gauss–Markov process (Singer: white jerk of PSD `jerk_psd`,
// time constant `accel_tau_s`; a random walk when that is 0) plus white acceleration noise;
// the rate sensors are measurements, not the input:
//     z_i = (1 + s_i)·a_iᵀ·ω̄ + b_i + g_i + n_i,   ω̄ = ω − α·lag (the block's mean sample time).
// Tracker k measures q_inertial_from_stk = q ⊗ C_k, C_k = q_ref_from_stk (C_1 = 1, C_2 = Λ⁻¹).
#pragma once

#include <Eigen/Core>
#include <array>

#include "pipeline/quat.hpp"

namespace orientd {

inline constexpr int kKfN = 18;
using KfVec = Eigen::Matrix<double, kKfN, 1>;
using KfMat = Eigen::Matrix<double, kKfN, kKfN>;

struct KalmanProcessNoise {
  double jerk_psd = 0.0;      // rad²/s⁵ (drives α)
  double accel_tau_s = 0.0;   // α decays with this time constant (Singer model); 0: a random walk
  double accel_psd = 0.0;     // rad²/s³ (white acceleration)
  double bias_psd = 0.0;      // rad²/s³ (offset random walk)
  double gm_sigma_rad_s = 0.0;
  double gm_tau_s = 1.0;
};

class KalmanFilter {
 public:
  // Indices of the error-state blocks.
  static constexpr int kTheta = 0, kOmega = 3, kAlpha = 6, kBias = 9, kGm = 12, kScale = 15;

  // Sensitive axes of the three rate sensors in the reference frame.
  void set_axes(const std::array<Vec3, 3>& axes) { axes_ = axes; }

  void reset(const Quat& q, const KfVec& sigma0);
  // Brings the state dt_s forward (dt_s ≥ 0).
  void predict(double dt_s, const KalmanProcessNoise& n);

  struct Innovation {
    Vec3 nu = Vec3::Zero();   // z − h
    Vec3 s_diag = Vec3::Zero();  // diag of H P Hᵀ + R
    double nis = 0.0;         // νᵀ S⁻¹ ν
  };
  // One block mean of the three sensors (rad/s, ground k and b applied), its mean sample time
  // `lag_s` before the filter's time, and the variance of each mean.
  Innovation update_gyro(const Vec3& z_rad_s, double lag_s, const Vec3& r_var);
  // A tracker attitude q_inertial_from_stk with C = q_ref_from_stk and measurement covariance
  // `r_stk` (in the tracker's axes). Rejected (state unchanged) if its NIS exceeds gate_nis.
  bool update_tracker(const Quat& q_meas, const Quat& c_ref_from_stk, const Mat3& r_stk, double gate_nis,
                      double* nis_out);

  const Quat& q() const { return q_; }
  const Vec3& omega() const { return omega_; }
  const Vec3& alpha() const { return alpha_; }
  const Vec3& bias() const { return bias_; }
  const Vec3& scale() const { return scale_; }
  const KfMat& P() const { return P_; }
  // Overrides sensor i's offset/scale (restored calibration) and its 1σ.
  void set_bias(int i, double b_rad_s, double sigma_rad_s);
  void set_scale(int i, double s, double sigma);
  // Adds `var` to the variance of error-state component `index` (a model change).
  void inflate(int index, double var) { P_(index, index) += var; }
  Vec3 sigma(int block) const { return P_.diagonal().segment<3>(block).cwiseSqrt(); }

 private:
  void inject(const KfVec& dx);
  Quat q_ = quat_identity();
  Vec3 omega_ = Vec3::Zero(), alpha_ = Vec3::Zero(), bias_ = Vec3::Zero(), gm_ = Vec3::Zero(), scale_ = Vec3::Zero();
  KfMat P_ = KfMat::Identity();
  std::array<Vec3, 3> axes_{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
};

}  // namespace orientd
