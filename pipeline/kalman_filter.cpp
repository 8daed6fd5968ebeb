#include "pipeline/kalman_filter.hpp"

#include <cmath>

namespace orientd {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

void KalmanFilter::reset(const Quat& q, const KfVec& sigma0) {
  q_ = q.normalized();
  omega_ = alpha_ = bias_ = gm_ = scale_ = Vec3::Zero();
  P_ = sigma0.cwiseAbs2().asDiagonal();
}

void KalmanFilter::predict(double dt, const KalmanProcessNoise& n) {
  if (!(dt > 0.0)) return;
  const Vec3 w_mid = omega_ + 0.5 * dt * alpha_;
  q_ = integrate_body_rate(q_, w_mid, dt);
  omega_ += alpha_ * dt;
  const double phi = std::exp(-dt / n.gm_tau_s);
  const double phi_a = n.accel_tau_s > 0.0 ? std::exp(-dt / n.accel_tau_s) : 1.0;
  gm_ *= phi;
  alpha_ *= phi_a;

  // Φ = I except the kinematic chain θ ← ω ← α and the Gauss–Markov decay. Written out by blocks
  // (Φ P Φᵀ with a dense 18×18 Φ costs four times as much, and this runs per block).
  const Mat3 a = Mat3::Identity() - skew(w_mid) * dt;  // Φ_θθ
  const double dt2 = 0.5 * dt * dt;
  // Rows: P' = Φ P, then P'' = P' Φᵀ, each touching only the rows/columns Φ mixes.
  KfMat& P = P_;
  // Row blocks of Φ P.
  Eigen::Matrix<double, 3, kKfN> rt = a * P.middleRows<3>(kTheta) + dt * P.middleRows<3>(kOmega) + dt2 * P.middleRows<3>(kAlpha);
  Eigen::Matrix<double, 3, kKfN> rw = P.middleRows<3>(kOmega) + dt * P.middleRows<3>(kAlpha);
  P.middleRows<3>(kTheta) = rt;
  P.middleRows<3>(kOmega) = rw;
  P.middleRows<3>(kGm) *= phi;
  P.middleRows<3>(kAlpha) *= phi_a;
  // Column blocks of (Φ P) Φᵀ.
  Eigen::Matrix<double, kKfN, 3> ct = P.middleCols<3>(kTheta) * a.transpose() + dt * P.middleCols<3>(kOmega) + dt2 * P.middleCols<3>(kAlpha);
  Eigen::Matrix<double, kKfN, 3> cw = P.middleCols<3>(kOmega) + dt * P.middleCols<3>(kAlpha);
  P.middleCols<3>(kTheta) = ct;
  P.middleCols<3>(kOmega) = cw;
  P.middleCols<3>(kGm) *= phi;
  P.middleCols<3>(kAlpha) *= phi_a;

  // Q of a triple integrator driven by white jerk (PSD qj) plus a double integrator driven by
  // white acceleration (PSD qa), per axis (the Singer decay over one block, dt ≪ τ, is left out
  // of Q).
  const double qj = n.jerk_psd, qa = n.accel_psd;
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  const double q_tt = qj * d5 / 20.0 + qa * d3 / 3.0, q_tw = qj * d4 / 8.0 + qa * d2 / 2.0, q_ta = qj * d3 / 6.0;
  const double q_ww = qj * d3 / 3.0 + qa * dt, q_wa = qj * d2 / 2.0, q_aa = qj * dt;
  const double q_bb = n.bias_psd * dt, q_gg = n.gm_sigma_rad_s * n.gm_sigma_rad_s * (1.0 - phi * phi);
  for (int i = 0; i < 3; ++i) {
    P(kTheta + i, kTheta + i) += q_tt;
    P(kTheta + i, kOmega + i) += q_tw;
    P(kOmega + i, kTheta + i) += q_tw;
    P(kTheta + i, kAlpha + i) += q_ta;
    P(kAlpha + i, kTheta + i) += q_ta;
    P(kOmega + i, kOmega + i) += q_ww;
    P(kOmega + i, kAlpha + i) += q_wa;
    P(kAlpha + i, kOmega + i) += q_wa;
    P(kAlpha + i, kAlpha + i) += q_aa;
    P(kBias + i, kBias + i) += q_bb;
    P(kGm + i, kGm + i) += q_gg;
  }
}

void KalmanFilter::inject(const KfVec& dx) {
  q_ = (q_ * exp_rotvec(dx.segment<3>(kTheta))).normalized();
  omega_ += dx.segment<3>(kOmega);
  alpha_ += dx.segment<3>(kAlpha);
  bias_ += dx.segment<3>(kBias);
  gm_ += dx.segment<3>(kGm);
  scale_ += dx.segment<3>(kScale);
}

KalmanFilter::Innovation KalmanFilter::update_gyro(const Vec3& z, double lag_s, const Vec3& r_var) {
  // Three scalar updates, one per sensor (their noises are independent): no 18×3 gain, no 3×3
  // inverse, and each uses the state the previous one left.
  Innovation out;
  for (int i = 0; i < 3; ++i) {
    const Vec3& ax = axes_[i];
    const Vec3 w_mean = omega_ - alpha_ * lag_s;
    const double gain = 1.0 + scale_[i];
    const double h = gain * ax.dot(w_mean) + bias_[i] + gm_[i];
    Eigen::Matrix<double, 1, kKfN> H = Eigen::Matrix<double, 1, kKfN>::Zero();
    H.segment<3>(kOmega) = gain * ax.transpose();
    H.segment<3>(kAlpha) = -gain * lag_s * ax.transpose();
    H(kBias + i) = 1.0;
    H(kGm + i) = 1.0;
    H(kScale + i) = ax.dot(w_mean);
    const KfVec ph = P_ * H.transpose();
    const double s = H.dot(ph) + r_var[i];
    const double nu = z[i] - h;
    const KfVec k = ph / s;
    P_.noalias() -= k * ph.transpose();
    inject(k * nu);
    out.nu[i] = nu;
    out.s_diag[i] = s;
    out.nis += nu * nu / s;
  }
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return out;
}

bool KalmanFilter::update_tracker(const Quat& q_meas, const Quat& c, const Mat3& r_stk, double gate_nis, double* nis_out) {
  const Quat q_pred = q_ * c;
  const Vec3 r = log_rotvec(align_hemisphere(q_pred.conjugate() * q_meas, quat_identity()));
  // exp(δθ) ⊗ C = C ⊗ exp(Cᵀδθ): the residual in the tracker's axes is R_stk_from_ref·δθ.
  const Mat3 h = c.toRotationMatrix().transpose();
  const Eigen::Matrix<double, kKfN, 3> ph = P_.middleCols<3>(kTheta) * h.transpose();
  const Mat3 s = h * ph.middleRows<3>(kTheta) + r_stk;
  const Eigen::LDLT<Mat3> ldlt(s);
  const Vec3 s_inv_r = ldlt.solve(r);
  const double nis = r.dot(s_inv_r);
  if (nis_out != nullptr) *nis_out = nis;
  if (!(nis <= gate_nis)) return false;
  const Eigen::Matrix<double, kKfN, 3> k = ldlt.solve(ph.transpose()).transpose();
  P_.noalias() -= k * ph.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  inject(ph * s_inv_r);
  return true;
}

void KalmanFilter::set_bias(int i, double b, double sigma) {
  bias_[i] = b;
  P_.row(kBias + i).setZero();
  P_.col(kBias + i).setZero();
  P_(kBias + i, kBias + i) = sigma * sigma;
}

void KalmanFilter::set_scale(int i, double s, double sigma) {
  scale_[i] = s;
  P_.row(kScale + i).setZero();
  P_.col(kScale + i).setZero();
  P_(kScale + i, kScale + i) = sigma * sigma;
}

}  // namespace orientd
