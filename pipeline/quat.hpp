// Quaternion and rotation-vector helpers. THE convention of orientd, written once:
//
//   * Hamilton quaternions, scalar first: q = (q0, q1, q2, q3) = (w, x, y, z).
//   * A quaternion named q_A_from_B (or "q of frame B in A") rotates a vector's coordinates from
//     frame B into frame A:  v_A = q ⊗ v_B ⊗ q*.  "Attitude of frame B" means q_inertial_from_B.
//   * Composition: q_A_from_C = q_A_from_B ⊗ q_B_from_C.
//   * Body-frame increments multiply on the right: q(t+dt) = q(t) ⊗ exp(ω_B dt).
//   * Small rotations: F(ξ) = exp(ξ) is the quaternion of rotation vector ξ (angle |ξ| about ξ/|ξ|).
//
// Eigen::Quaterniond stores (x, y, z, w) but its constructor takes (w, x, y, z) and its
// toRotationMatrix() returns the matrix R with R·v = q ⊗ v ⊗ q*, i.e. R = R_A_from_B for
// q_A_from_B: consistent with the above. Always build quaternions through `quat_wxyz` below.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace orientd {

using Quat = Eigen::Quaterniond;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kArcsecPerRad = 180.0 * 3600.0 / kPi;
inline constexpr double kRadPerArcsec = 1.0 / kArcsecPerRad;
inline constexpr double kRadPerDeg = kPi / 180.0;

inline Quat quat_wxyz(double w, double x, double y, double z) { return Quat(w, x, y, z); }
inline Quat quat_identity() { return Quat(1.0, 0.0, 0.0, 0.0); }

// True if every component is finite and the norm is within `tol` of 1.
bool is_unit_quaternion(const Quat& q, double tol);

// q or -q, whichever has non-negative dot product with `ref` (same rotation, same hemisphere).
Quat align_hemisphere(const Quat& q, const Quat& ref);

// Quaternion of rotation vector v (radians); series expansion below 1e-4 rad keeps full precision.
Quat exp_rotvec(const Vec3& v);

// Rotation vector of q, the shortest one (angle in [0, π]); inverse of exp_rotvec.
Vec3 log_rotvec(const Quat& q);

// Rotation angle between two attitudes, radians in [0, π], insensitive to q ≡ -q.
double angle_between(const Quat& a, const Quat& b);

// Rotation vector of the error a⁻¹ ⊗ b, expressed in a's frame (shortest).
inline Vec3 error_rotvec(const Quat& a, const Quat& b) { return log_rotvec(a.conjugate() * b); }

// q ⊗ exp(omega·dt) with renormalisation: one body-frame integration step.
Quat integrate_body_rate(const Quat& q, const Vec3& omega_rad_s, double dt_s);

}  // namespace orientd
