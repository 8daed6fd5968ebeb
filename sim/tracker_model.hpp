// The star-tracker measurement model: the true attitude of the tracker's frame turned by a
// Gaussian rotation vector with 1σ `sigma_rad` about the tracker's own X, Y, Z (boresight).
#pragma once

#include "pipeline/quat.hpp"
#include "sim/rng.hpp"

namespace orientd::sim {

// The error rotation vector, in the tracker's frame.
inline Vec3 tracker_error_rotvec(const Vec3& sigma_rad, Rng& rng) { return sigma_rad.cwiseProduct(normal_vec3(rng)); }

// The simulated mounting: tracker 1 is the body frame, tracker 2 is it turned by the boresight
// angle about X (boresights that far apart).
inline Quat q_st1_from_st2(double boresight_angle_deg) { return exp_rotvec(Vec3::UnitX() * (boresight_angle_deg * kRadPerDeg)); }

inline Quat measure_tracker(const Quat& q_inertial_from_st, const Vec3& sigma_rad, Rng& rng) {
  return (q_inertial_from_st * exp_rotvec(tracker_error_rotvec(sigma_rad, rng))).normalized();
}

}  // namespace orientd::sim
