// The paper's Fig. 3 experiment: two trackers with boresights `angle` apart (tracker 2 turned
// about tracker 1's X), attitudes spread over the equatorial plane (the paper's Fig. 2), 2/2/20″
// noise; per-axis RMS error (″, tracker 1's axes) of the fused attitude and of each tracker alone.
#pragma once

#include <cstdint>

#include "pipeline/quat.hpp"

namespace orientd::sim {

struct FusionStudy {
  double angle_deg = 0;
  Vec3 fused_arcsec = Vec3::Zero();
  Vec3 tracker1_arcsec = Vec3::Zero();
  Vec3 tracker2_arcsec = Vec3::Zero();  // tracker 2 alone, expressed in tracker 1's frame
};

FusionStudy fusion_vs_angle(double angle_deg, int samples, std::uint64_t seed);

}  // namespace orientd::sim
