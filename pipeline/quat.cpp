#include "pipeline/quat.hpp"

namespace orientd {

bool is_unit_quaternion(const Quat& q, double tol) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  if (!std::isfinite(w) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  return std::fabs(n - 1.0) <= tol;
}

Quat align_hemisphere(const Quat& q, const Quat& ref) {
  if (q.coeffs().dot(ref.coeffs()) < 0.0) return Quat(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

Quat exp_rotvec(const Vec3& v) {
  const double angle = v.norm();
  const double half = 0.5 * angle;
  double s;  // sin(|v|/2)/|v|
  double c;
  if (angle < 1e-4) {
    // Taylor series; the next term (angle^4/3840) is below 1e-19 here.
    const double a2 = angle * angle;
    s = 0.5 - a2 / 48.0;
    c = 1.0 - a2 / 8.0;
  } else {
    s = std::sin(half) / angle;
    c = std::cos(half);
  }
  Quat q(c, s * v.x(), s * v.y(), s * v.z());
  q.normalize();
  return q;
}

Vec3 log_rotvec(const Quat& q_in) {
  // Shortest rotation: take the representative with w >= 0.
  const Quat q = q_in.w() < 0.0 ? Quat(-q_in.w(), -q_in.x(), -q_in.y(), -q_in.z()) : q_in;
  const Vec3 u(q.x(), q.y(), q.z());
  const double sin_half = u.norm();
  const double w = q.w();
  // angle = 2·atan2(|u|, w) is accurate at both ends, unlike 2·acos(w) near 0.
  if (sin_half < 1e-8) {
    // angle/sin(angle/2) -> 2·(1 + sin_half²/6 ...)/w
    return u * (2.0 / w);
  }
  const double angle = 2.0 * std::atan2(sin_half, w);
  return u * (angle / sin_half);
}

double angle_between(const Quat& a, const Quat& b) { return log_rotvec(a.conjugate() * b).norm(); }

Quat integrate_body_rate(const Quat& q, const Vec3& omega_rad_s, double dt_s) {
  Quat r = q * exp_rotvec(omega_rad_s * dt_s);
  r.normalize();
  return r;
}

}  // namespace orientd
