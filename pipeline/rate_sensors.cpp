#include "pipeline/rate_sensors.hpp"

#include <cmath>

namespace orientd {

RateSensorTriad::RateSensorTriad(const GyroConfig& cfg) {
  Mat3 a;
  for (int i = 0; i < 3; ++i) {
    axes_[i] = cfg.sensors[i].axis_ref.normalized();
    a.row(i) = axes_[i].transpose();
    min_[i] = cfg.sensors[i].valid_min;
    max_[i] = cfg.sensors[i].valid_max;
    ground_.scale_per_rad_s[i] = cfg.sensors[i].scale_per_rad_s;
    ground_.offset[i] = cfg.sensors[i].offset;
  }
  // The config loader rejects singular axis sets; for an orthonormal triad this is the transpose.
  sensor_to_ref_ = a.inverse();
}

SensorParams RateSensorTriad::ground() const { return ground_; }

bool RateSensorTriad::in_range(const std::array<double, 3>& u) const {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(u[i]) || u[i] < min_[i] || u[i] > max_[i]) return false;
  return true;
}

Vec3 RateSensorTriad::omega_ref_rad_s(const std::array<double, 3>& u, const SensorParams& p) const {
  Vec3 w;
  for (int i = 0; i < 3; ++i) w[i] = (u[i] - p.offset[i]) / p.scale_per_rad_s[i];
  return sensor_to_ref_ * w;
}

}  // namespace orientd
