#include "pipeline/kalman_filter.hpp"

#include <cmath>

namespace orientd {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// A residual term's rate is ω0 times its angle (both stationary, uncorrelated).
double term_omega0(const KalmanResidualTerm& t) { return 2.0 * kPi * t.f0_hz; }

// The covariance of the sum of the 3-wide state blocks starting at first[] (P's blocks summed).
Mat3 summed_cov(const KfMat& P, const std::array<int, 1 + kKfResidualTerms>& first) {
  Mat3 c = Mat3::Zero();
  for (const int a : first)
    for (const int b : first) c += P.block<3, 3>(a, b);
  return c;
}

// A smooth-motion block (θ or ω) and the residual terms' blocks of the same kind.
std::array<int, 1 + kKfResidualTerms> with_residual(int base, bool rate) {
  std::array<int, 1 + kKfResidualTerms> b{};
  b[0] = base;
  for (int k = 0; k < kKfResidualTerms; ++k) b[1 + k] = rate ? KalmanFilter::residual_rate(k) : KalmanFilter::residual_angle(k);
  return b;
}

}  // namespace

void KalmanFilter::reset(const Quat& q, const KfVec& sigma0) {
  q_ = q.normalized();
  omega_ = alpha_ = bias_ = gm_ = scale_ = Vec3::Zero();
  P_ = sigma0.cwiseAbs2().asDiagonal();
  reset_residual();
}

void KalmanFilter::reset_residual() {
  res_x_.fill(Vec3::Zero());
  res_v_.fill(Vec3::Zero());
  P_.middleRows<6 * kKfResidualTerms>(kResidual).setZero();
  P_.middleCols<6 * kKfResidualTerms>(kResidual).setZero();
  for (int i = 0; i < 3; ++i)
    if (residual_on_[i]) set_residual_stationary(i);
}

void KalmanFilter::set_residual_stationary(int a) {
  for (int k = 0; k < kKfResidualTerms; ++k) {
    const double sx = residual_[k].sigma_rad, sv = term_omega0(residual_[k]) * sx;
    P_(residual_angle(k) + a, residual_angle(k) + a) = sx * sx;
    P_(residual_rate(k) + a, residual_rate(k) + a) = sv * sv;
  }
}

void KalmanFilter::set_residual_axis(int a, bool on) {
  if (residual_on_[a] == on) return;
  residual_on_[a] = on;
  if (on) {
    set_residual_stationary(a);
    return;
  }
  // θ_a += Σ x_k,a and ω_a += Σ v_k,a (state and covariance: P ← J P Jᵀ by rows, then columns).
  double x_sum = 0.0;
  for (int k = 0; k < kKfResidualTerms; ++k) {
    x_sum += res_x_[k][a];
    omega_[a] += res_v_[k][a];
    P_.row(kTheta + a) += P_.row(residual_angle(k) + a);
    P_.row(kOmega + a) += P_.row(residual_rate(k) + a);
  }
  for (int k = 0; k < kKfResidualTerms; ++k) {
    P_.col(kTheta + a) += P_.col(residual_angle(k) + a);
    P_.col(kOmega + a) += P_.col(residual_rate(k) + a);
  }
  q_ = (q_ * exp_rotvec(Vec3::Unit(a) * x_sum)).normalized();
  for (int k = 0; k < kKfResidualTerms; ++k) {
    res_x_[k][a] = 0.0;
    res_v_[k][a] = 0.0;
    for (const int i : {residual_angle(k) + a, residual_rate(k) + a}) {
      P_.row(i).setZero();
      P_.col(i).setZero();
    }
  }
}

Vec3 KalmanFilter::residual_angle_sum() const {
  Vec3 r = Vec3::Zero();
  for (const Vec3& x : res_x_) r += x;
  return r;
}

Vec3 KalmanFilter::residual_rate_sum() const {
  Vec3 r = Vec3::Zero();
  for (const Vec3& v : res_v_) r += v;
  return r;
}

Quat KalmanFilter::attitude() const { return (q_ * exp_rotvec(residual_angle_sum())).normalized(); }
Vec3 KalmanFilter::rate() const { return omega_ + residual_rate_sum(); }

Mat3 KalmanFilter::attitude_cov() const {
  return summed_cov(P_, with_residual(kTheta, false));
}

Mat3 KalmanFilter::rate_cov() const {
  return summed_cov(P_, with_residual(kOmega, true));
}

// Each term, per axis, is the damped oscillator ẍ + 2ζω0·ẋ + ω0²·x = w with ζ = 1/√2, whose
// transition over dt is exact (e^{A·dt} in closed form) and whose process noise is
// P∞ − Φ P∞ Φᵀ, P∞ = diag(σ², (ω0σ)²): exact for a stationary process at any dt.
void KalmanFilter::predict_residual(double dt) {
  for (int k = 0; k < kKfResidualTerms; ++k) {
    const KalmanResidualTerm& term = residual_[k];
    if (!(term.sigma_rad > 0.0)) continue;
    const double w0 = term_omega0(term);
    const double a = w0 / std::sqrt(2.0);  // ζ·ω0, equal to the damped frequency at ζ = 1/√2
    const double e = std::exp(-a * dt), c = std::cos(a * dt), sn = std::sin(a * dt);
    const double p11 = e * (c + sn), p12 = e * sn / a, p21 = -e * w0 * w0 * sn / a, p22 = e * (c - sn);
    const int ix = residual_angle(k), iv = residual_rate(k);
    Eigen::Matrix<double, 3, kKfN> rx = p11 * P_.middleRows<3>(ix) + p12 * P_.middleRows<3>(iv);
    Eigen::Matrix<double, 3, kKfN> rv = p21 * P_.middleRows<3>(ix) + p22 * P_.middleRows<3>(iv);
    P_.middleRows<3>(ix) = rx;
    P_.middleRows<3>(iv) = rv;
    Eigen::Matrix<double, kKfN, 3> cx = p11 * P_.middleCols<3>(ix) + p12 * P_.middleCols<3>(iv);
    Eigen::Matrix<double, kKfN, 3> cv = p21 * P_.middleCols<3>(ix) + p22 * P_.middleCols<3>(iv);
    P_.middleCols<3>(ix) = cx;
    P_.middleCols<3>(iv) = cv;
    const Vec3 x = res_x_[k], v = res_v_[k];
    res_x_[k] = p11 * x + p12 * v;
    res_v_[k] = p21 * x + p22 * v;
    const double sx2 = term.sigma_rad * term.sigma_rad, sv2 = w0 * w0 * sx2;
    const double q11 = sx2 - (p11 * p11 * sx2 + p12 * p12 * sv2);
    const double q12 = -(p11 * p21 * sx2 + p12 * p22 * sv2);
    const double q22 = sv2 - (p21 * p21 * sx2 + p22 * p22 * sv2);
    for (int i = 0; i < 3; ++i) {
      if (!residual_on_[i]) continue;
      P_(ix + i, ix + i) += q11;
      P_(ix + i, iv + i) += q12;
      P_(iv + i, ix + i) += q12;
      P_(iv + i, iv + i) += q22;
    }
  }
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
  const double qa = n.accel_psd;
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  const double q_bb = n.bias_psd * dt, q_gg = n.gm_sigma_rad_s * n.gm_sigma_rad_s * (1.0 - phi * phi);
  for (int i = 0; i < 3; ++i) {
    const double qj = n.jerk_psd[i];
    const double q_tt = qj * d5 / 20.0 + qa * d3 / 3.0, q_tw = qj * d4 / 8.0 + qa * d2 / 2.0, q_ta = qj * d3 / 6.0;
    const double q_ww = qj * d3 / 3.0 + qa * dt, q_wa = qj * d2 / 2.0, q_aa = qj * dt;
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
  predict_residual(dt);
}

std::array<bool, 3> KalmanFilter::scale_considered() const {
  std::array<bool, 3> c{};
  for (int i = 0; i < 3; ++i) c[i] = std::fabs(axes_[i].dot(omega_)) < scale_min_rate_rad_s_;
  return c;
}

// With the gain K' = K except zero rows for the consider states c, Joseph's form
// (I − K'H)P(I − K'H)ᵀ + K'RK'ᵀ equals the optimal update P − K·H·P everywhere but the c × c
// block, which stays as it was: so the optimal update is made, then that block put back.
void KalmanFilter::keep_considered(const std::array<bool, 3>& considered, const Mat3& before, KfVec& dx) {
  for (int a = 0; a < 3; ++a) {
    if (!considered[a]) continue;
    dx[kScale + a] = 0.0;
    for (int b = 0; b < 3; ++b)
      if (considered[b]) P_(kScale + a, kScale + b) = before(a, b);
  }
}

void KalmanFilter::inject(const KfVec& dx) {
  q_ = (q_ * exp_rotvec(dx.segment<3>(kTheta))).normalized();
  omega_ += dx.segment<3>(kOmega);
  alpha_ += dx.segment<3>(kAlpha);
  bias_ += dx.segment<3>(kBias);
  gm_ += dx.segment<3>(kGm);
  scale_ += dx.segment<3>(kScale);
  for (int k = 0; k < kKfResidualTerms; ++k) {
    res_x_[k] += dx.segment<3>(residual_angle(k));
    res_v_[k] += dx.segment<3>(residual_rate(k));
  }
}

KalmanFilter::Innovation KalmanFilter::update_gyro(const Vec3& z, double lag_s, const Vec3& r_var) {
  // Three scalar updates, one per sensor (their noises are independent): no 18×3 gain, no 3×3
  // inverse, and each uses the state the previous one left.
  // The residual's rate counts at the block's end (its change over the block's lag, about
  // 2″/s² × 25 ms, is left out).
  Innovation out;
  const auto considered = scale_considered();
  for (int i = 0; i < 3; ++i) {
    const Vec3& ax = axes_[i];
    const Vec3 w_mean = omega_ - alpha_ * lag_s + residual_rate_sum();
    const double gain = 1.0 + scale_[i];
    const double h = gain * ax.dot(w_mean) + bias_[i] + gm_[i];
    // H is sparse (ω, α, v_k along the axis; this sensor's b, g and s): P·Hᵀ by its columns.
    const Vec3 h_w = gain * ax, h_a = -gain * lag_s * ax;
    const double h_s = ax.dot(w_mean);
    KfVec ph = P_.middleCols<3>(kOmega) * h_w + P_.middleCols<3>(kAlpha) * h_a + P_.col(kBias + i) + P_.col(kGm + i) +
               P_.col(kScale + i) * h_s;
    for (int k = 0; k < kKfResidualTerms; ++k) ph.noalias() += P_.middleCols<3>(residual_rate(k)) * h_w;
    double hph = h_w.dot(ph.segment<3>(kOmega)) + h_a.dot(ph.segment<3>(kAlpha)) + ph[kBias + i] + ph[kGm + i] + h_s * ph[kScale + i];
    for (int k = 0; k < kKfResidualTerms; ++k) hph += h_w.dot(ph.segment<3>(residual_rate(k)));
    const double s = hph + r_var[i];
    const double nu = z[i] - h;
    const KfVec k = ph / s;
    const Mat3 scale_cov = P_.block<3, 3>(kScale, kScale);
    P_.noalias() -= k * ph.transpose();
    KfVec dx = k * nu;
    keep_considered(considered, scale_cov, dx);
    inject(dx);
    out.nu[i] = nu;
    out.s_diag[i] = s;
    out.nis += nu * nu / s;
  }
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return out;
}

bool KalmanFilter::update_tracker(const Quat& q_meas, const Quat& c, const Mat3& r_stk, double gate_nis, double* nis_out,
                                  Vec3* axis_log_lik_out, const Mat3* r_slow_stk, double* nis_expected_out) {
  const Quat q_pred = attitude() * c;
  const Vec3 r = log_rotvec(align_hemisphere(q_pred.conjugate() * q_meas, quat_identity()));
  // exp(δθ) ⊗ C = C ⊗ exp(Cᵀδθ): the residual in the tracker's axes is R_stk_from_ref·δθ. The
  // residual's angles enter as δθ does (their products with δθ, arcseconds squared, left out).
  const Mat3 h = c.toRotationMatrix().transpose();
  Eigen::Matrix<double, kKfN, 3> p_att = P_.middleCols<3>(kTheta);
  for (int k = 0; k < kKfResidualTerms; ++k) p_att += P_.middleCols<3>(residual_angle(k));
  const Eigen::Matrix<double, kKfN, 3> ph = p_att * h.transpose();
  Eigen::Matrix<double, 3, 3> hph = ph.middleRows<3>(kTheta);
  for (int k = 0; k < kKfResidualTerms; ++k) hph += ph.middleRows<3>(residual_angle(k));
  const Mat3 s = h * hph + r_stk;
  const Eigen::LDLT<Mat3> ldlt(s);
  const Vec3 s_inv_r = ldlt.solve(r);
  const double nis = r.dot(s_inv_r);
  if (nis_out != nullptr) *nis_out = nis;
  if (nis_expected_out != nullptr) *nis_expected_out = 3.0 + (r_slow_stk != nullptr ? ldlt.solve(*r_slow_stk).trace() : 0.0);
  if (axis_log_lik_out != nullptr) {
    const Vec3 nu_ref = h.transpose() * r;
    const Mat3 s_ref = h.transpose() * s * h;
    for (int a = 0; a < 3; ++a)
      (*axis_log_lik_out)[a] = -0.5 * (std::log(s_ref(a, a)) + std::min(nu_ref[a] * nu_ref[a] / s_ref(a, a), gate_nis));
  }
  if (!(nis <= gate_nis)) return false;
  const Eigen::Matrix<double, kKfN, 3> k = ldlt.solve(ph.transpose()).transpose();
  const auto considered = scale_considered();
  const Mat3 scale_cov = P_.block<3, 3>(kScale, kScale);
  P_.noalias() -= k * ph.transpose();
  KfVec dx = ph * s_inv_r;
  keep_considered(considered, scale_cov, dx);
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  inject(dx);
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
