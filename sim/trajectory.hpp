// Truth trajectories: the body rate as a function of time, and its attitude by fine integration.
//
// A profile is a constant base rate (e.g. orbital pointing), plus segments during which a rate
// about a fixed body axis ramps linearly (accelerate / coast / decelerate), plus a small
// sinusoidal control jitter. The attitude is integrated per 700 Hz sample by a fourth-order Magnus
// step (the rate is smooth within a step), so the truth is far more accurate than any sensor.
#pragma once

#include <atomic>
#include <vector>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"

namespace orientd::sim {

struct RateSegment {
  double t_start_s;
  double duration_s;
  Vec3 axis_body;        // unit
  double rate_start_rad_s;
  double rate_end_rad_s;
};

struct Jitter {
  Vec3 amplitude_rad_s;
  double frequency_hz;
  double phase_rad;
};

struct RateProfile {
  Vec3 base_rad_s = Vec3::Zero();
  std::vector<RateSegment> segments;  // each adds its rate to the base over [start, start + duration)
  std::vector<Jitter> jitter;
  Vec3 omega_body_rad_s(double t_s) const;
};

// Attitude of the body frame over [0, duration], stored at `store_rate_hz`; q_at interpolates by
// integrating from the stored point before t.
class Truth {
 public:
  // `cancel` (may be null) is polled while integrating; once it is true the table stops where it
  // is (q_at then holds the last attitude) and the caller is expected to discard the result.
  Truth(const RateProfile& profile, const Quat& q0_inertial_from_body, double duration_s, double store_rate_hz,
        const std::atomic<bool>* cancel = nullptr);
  Quat q_at(double t_s) const;
  Vec3 omega_at(double t_s) const { return profile_.omega_body_rad_s(t_s); }

 private:
  RateProfile profile_;
  double dt_s_;
  std::vector<Quat> q_;
};

}  // namespace orientd::sim
