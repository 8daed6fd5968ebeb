#include "sim/trajectory.hpp"

#include <cmath>

namespace orientd::sim {

Vec3 RateProfile::omega_body_rad_s(double t) const {
  Vec3 w = base_rad_s;
  for (const auto& s : segments) {
    if (t < s.t_start_s) continue;
    const double u = (t - s.t_start_s) / s.duration_s;
    if (u < 1.0) w += s.axis_body * (s.rate_start_rad_s + (s.rate_end_rad_s - s.rate_start_rad_s) * u);
  }
  for (const auto& j : jitter) w += j.amplitude_rad_s * std::sin(2.0 * kPi * j.frequency_hz * t + j.phase_rad);
  return w;
}

namespace {
// One step of the attitude by the fourth-order Magnus expansion (two Gauss–Legendre points):
// the rotation vector (h/2)(ω1 + ω2) + (√3/12) h² ω1 × ω2 for the body-frame kinematics
// q̇ = ½ q ⊗ ω. After 100 s of 700 Hz steps through a slew with jitter, it and the 20 midpoint
// sub-steps it replaces were both within 4e-5″ of 400 midpoint sub-steps (the round-off floor;
// with the cross term's sign reversed, 5e-5″), at a tenth of the cost: the sub-steps were
// most of an accuracy test's time.
Quat step(const RateProfile& p, Quat q, double t0, double dt) {
  constexpr double kGauss = 0.28867513459481288225;  // √3/6
  constexpr double kCross = 0.14433756729740644113;  // √3/12
  const Vec3 w1 = p.omega_body_rad_s(t0 + (0.5 - kGauss) * dt);
  const Vec3 w2 = p.omega_body_rad_s(t0 + (0.5 + kGauss) * dt);
  q = q * exp_rotvec(0.5 * dt * (w1 + w2) + kCross * dt * dt * w1.cross(w2));
  q.normalize();
  return q;
}
}  // namespace

Truth::Truth(const RateProfile& profile, const Quat& q0, double duration_s, double store_rate_hz,
             const std::atomic<bool>* cancel)
    : profile_(profile), dt_s_(1.0 / store_rate_hz) {
  const auto n = static_cast<std::size_t>(std::ceil(duration_s * store_rate_hz)) + 2;
  q_.reserve(n);
  Quat q = q0.normalized();
  q_.push_back(q);
  for (std::size_t i = 1; i < n; ++i) {
    if (cancel != nullptr && i % 4096 == 0 && cancel->load(std::memory_order_relaxed)) return;
    q = step(profile_, q, static_cast<double>(i - 1) * dt_s_, dt_s_);
    q_.push_back(q);
  }
}

Quat Truth::q_at(double t) const {
  if (t <= 0.0) return q_.front();
  auto i = static_cast<std::size_t>(std::floor(t / dt_s_));
  if (i >= q_.size() - 1) i = q_.size() - 1;
  const double t0 = static_cast<double>(i) * dt_s_;
  if (t - t0 <= 0.0) return q_[i];
  return step(profile_, q_[i], t0, t - t0);
}

}  // namespace orientd::sim
