// One tracker's CAN result with every field away from zero and the exposure time at the top of
// its 56 bits: the sample the DBC tests encode for tracker 1 or 2.
#pragma once

#include <cstdint>

#include "io/tracker_can.hpp"
#include "pipeline/quat.hpp"

namespace orientd::io {

inline TrackerMessage sample_tracker_message(int tracker) {
  TrackerMessage m;
  m.tracker_id = static_cast<std::uint8_t>(tracker);
  m.sequence = 200;
  m.status = kTrackerStatusValid;
  m.stars = 31;
  m.t_exposure_tracker_ns = 1234567890123456789ull & ((std::uint64_t{1} << 56) - 1);
  const Quat q = exp_rotvec(Vec3(0.3, -1.1, 0.4));
  m.q = {q.w(), q.x(), q.y(), q.z()};
  return m;
}

}  // namespace orientd::io
