// SPEC B.1: raw sensor signals U → rates on the sensitive axes → rates in the reference frame.
#pragma once

#include <array>

#include "pipeline/estimator_config.hpp"

namespace orientd {

// Current scale factor k and zero offset b of each sensor (ground values or calibrated).
struct SensorParams {
  std::array<double, 3> scale_per_rad_s{};
  std::array<double, 3> offset{};
};

class RateSensorTriad {
 public:
  explicit RateSensorTriad(const GyroConfig& cfg);

  // ω_ref = M · ((U − b) / k), M the inverse of the matrix whose rows are the sensitive axes.
  Vec3 omega_ref_rad_s(const std::array<double, 3>& u, const SensorParams& p) const;
  // True if every U is finite and inside its valid range.
  bool in_range(const std::array<double, 3>& u) const;
  const Vec3& axis(int i) const { return axes_[i]; }
  SensorParams ground() const;

 private:
  std::array<Vec3, 3> axes_;
  std::array<double, 3> min_{}, max_{};
  Mat3 sensor_to_ref_;
  SensorParams ground_;
};

}  // namespace orientd
