// The error-state (multiplicative) Kalman filter behind `estimator.kind = "kalman"`: the math
// only, no buffering or timing policy (pipeline/kalman_estimator.hpp owns those).
//
// Nominal state: the attitude q_inertial_from_ref, the body rate ω and angular acceleration α
// (reference frame), and per rate sensor i its offset b_i (rad/s, a random walk), the correlated
// part of its noise g_i (first-order Gauss–Markov, the long-T floor of Table 1) and its relative
// scale-factor error s_i. Their error state is 18-dimensional:
//     δθ (q = q̂ ⊗ exp(δθ)), δω, δα, δb, δg, δs,
// and the control residual below adds δx_k, δv_k per term.
// Motion model: α is a first-order Gauss–Markov process (Singer: white jerk of PSD `jerk_psd`,
// time constant `accel_tau_s`; a random walk when that is 0) plus white acceleration noise;
// the rate sensors are measurements, not the input:
//     z_i = (1 + s_i)·a_iᵀ·(ω̄ + Σ v_k) + b_i + g_i + n_i,   ω̄ = ω − α·lag (the block's mean sample time).
// The attitude-control residual (pipeline/residual_model.hpp) rides on top, per axis as a sum of
// second-order (Butterworth) Gauss–Markov terms fitted to its structure function, each with an angle x_k and
// a rate v_k (6 more error states per term): the true attitude is q ⊗ exp(Σ x_k), its rate
// ω + Σ v_k, where q, ω, α carry the orbit's smooth motion and manoeuvres.
// Tracker k measures q_inertial_from_stk = q ⊗ exp(Σ x_k) ⊗ C_k, C_k = q_ref_from_stk (C_1 = 1,
// C_2 = Λ⁻¹).
#pragma once

#include <Eigen/Core>
#include <array>

#include "pipeline/quat.hpp"

namespace orientd {

// Terms of the residual model carried (unused terms have zero variance and stay zero).
inline constexpr int kKfResidualTerms = 2;
inline constexpr int kKfN = 18 + 6 * kKfResidualTerms;
using KfVec = Eigen::Matrix<double, kKfN, 1>;
using KfMat = Eigen::Matrix<double, kKfN, kKfN>;

struct KalmanProcessNoise {
  Vec3 jerk_psd = Vec3::Zero();  // rad²/s⁵ per reference axis (drives α)
  double accel_tau_s = 0.0;   // α decays with this time constant (Singer model); 0: a random walk
  double accel_psd = 0.0;     // rad²/s³ (white acceleration)
  double bias_psd = 0.0;      // rad²/s³ (offset random walk)
  double gm_sigma_rad_s = 0.0;
  double gm_tau_s = 1.0;
};

// One term of the residual model, per axis: x'' + √2·ω0·x' + ω0²·x = white noise, ω0 = 2π·f0;
// stationary, its angle has RMS sigma_rad and its rate ω0·sigma_rad.
struct KalmanResidualTerm {
  double f0_hz = 0.0;
  double sigma_rad = 0.0;
};
using KalmanResidualModel = std::array<KalmanResidualTerm, kKfResidualTerms>;

class KalmanFilter {
 public:
  // Eigen's vectors are not zeroed by their default constructor; the residual's are, here (the
  // estimator reads rate() before its first reset).
  KalmanFilter() {
    res_x_.fill(Vec3::Zero());
    res_v_.fill(Vec3::Zero());
  }

  // Indices of the error-state blocks.
  static constexpr int kTheta = 0, kOmega = 3, kAlpha = 6, kBias = 9, kGm = 12, kScale = 15, kResidual = 18;
  static constexpr int residual_angle(int k) { return kResidual + 6 * k; }
  static constexpr int residual_rate(int k) { return kResidual + 6 * k + 3; }

  // Sensitive axes of the three rate sensors in the reference frame.
  void set_axes(const std::array<Vec3, 3>& axes) { axes_ = axes; }
  // Sensor i's scale-factor error is observable only through s_i·a_iᵀω, and at a small rate it
  // cannot be told from the offset; there the filter would still move it, on the innovations'
  // slight biases (a tracker's slowly varying error), far beyond what the data say (by up to
  // 8.7 % in 30 min of orbital flight with that error at 3″). So while |a_iᵀω| is below this
  // rate, s_i is a "consider" state (Schmidt–Kalman): it keeps its value and its variance, and
  // its covariance with the other states still shapes their gains. 0: always estimated.
  void set_scale_min_rate(double rad_s) { scale_min_rate_rad_s_ = rad_s; }
  // Which scale factors the next update holds (at the filter's current rate).
  std::array<bool, 3> scale_considered() const;

  // The residual model (all terms zero: none). Set before reset().
  void set_residual(const KalmanResidualModel& m) { residual_ = m; }
  bool has_residual() const {
    for (const auto& t : residual_)
      if (t.sigma_rad > 0.0) return true;
    return false;
  }
  // The residual states start at zero with their stationary covariance, whatever sigma0 says.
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
  // axis_log_lik_out, if given, gets the innovation's log-likelihood per reference axis (each
  // axis's marginal, its normalised square capped at gate_nis), to compare motion models.
  // nis_expected_out, if given, gets the NIS this result should average if the tracker's error
  // also has a slowly varying part of covariance `r_slow_stk` that the filter does not model
  // (it follows it rather than averaging it away): 3 + tr(S⁻¹·r_slow).
  bool update_tracker(const Quat& q_meas, const Quat& c_ref_from_stk, const Mat3& r_stk, double gate_nis,
                      double* nis_out, Vec3* axis_log_lik_out = nullptr, const Mat3* r_slow_stk = nullptr,
                      double* nis_expected_out = nullptr);
  // The residual states to zero and their covariance to the model's stationary one (on the axes
  // that carry it).
  void reset_residual();
  // Whether reference axis a carries the residual model. Turned off, the residual's angle and
  // rate on that axis are folded into the smooth motion (q, ω), errors included; turned on, they
  // start at zero with the stationary covariance.
  void set_residual_axis(int a, bool on);
  bool residual_axis(int a) const { return residual_on_[a]; }

  // The smooth motion (q, ω) and, with the residual on top, the spacecraft's (attitude(), rate()).
  const Quat& q() const { return q_; }
  const Vec3& omega() const { return omega_; }
  Quat attitude() const;
  Vec3 rate() const;
  Mat3 attitude_cov() const;  // of attitude()'s error, reference axes
  Mat3 rate_cov() const;      // of rate()'s error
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
  // The Schmidt update's two changes to an optimal one for the scale factors held now
  // (scale_considered()): their rows of the correction zeroed, and their own covariance block
  // (saved before the update as `before`) put back.
  void keep_considered(const std::array<bool, 3>& considered, const Mat3& before, KfVec& dx);
  void predict_residual(double dt_s);
  // Axis a's residual states get the stationary variance (their rows and columns zero before).
  void set_residual_stationary(int a);
  Vec3 residual_angle_sum() const;
  Vec3 residual_rate_sum() const;
  Quat q_ = quat_identity();
  KalmanResidualModel residual_{};
  std::array<bool, 3> residual_on_{true, true, true};
  std::array<Vec3, kKfResidualTerms> res_x_{}, res_v_{};
  Vec3 omega_ = Vec3::Zero(), alpha_ = Vec3::Zero(), bias_ = Vec3::Zero(), gm_ = Vec3::Zero(), scale_ = Vec3::Zero();
  KfMat P_ = KfMat::Identity();
  std::array<Vec3, 3> axes_{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  double scale_min_rate_rad_s_ = 0.0;
};

}  // namespace orientd
