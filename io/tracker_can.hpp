// The star trackers' CAN link (docs/tracker-protocol.md "CAN"): the serial frame's content
// (io/tracker_protocol.hpp) as four classic 8-byte frames per result, Intel byte order, at the
// tracker's base ID (tracker_link.can_id1 / can_id2) + 0..3:
//   +0  counter u8 | exposure time u56 ns (the tracker's time field modulo 2^56: 2.28 years)
//   +1  counter | q0 i28 | q1 i28          2^-27 per count (inertial from star-tracker frame)
//   +2  counter | q2 i28 | q3 i28
//   +3  counter | status u8 | stars u8 | tracker id u8 | 2 reserved (zero) | CRC-16 u16
// The counter is the result's sequence number, the same in all four frames; the CRC
// (CRC-16/CCITT-FALSE, LSB first) covers the counter and bytes 1..7 of +0..+2 and 1..5 of +3.
// Frames may arrive in any order; a set is complete when all four carry the same counter.
// TrackerCanAssembler is pure: frames in, results out, every frame it throws away counted.
#pragma once

#include <array>
#include <cstdint>

#include "io/can_frame.hpp"
#include "io/tracker_protocol.hpp"

namespace orientd::io {

inline constexpr std::size_t kTrackerCanFrames = 4;
inline constexpr double kTrackerCanQuatLsb = 1.0 / 134217728.0;  // 2^-27
inline constexpr unsigned kTrackerCanTimeBits = 56;

// Four frames at base_id + 0..3. q components are rounded to 2^-27 and saturated to ±1.
std::array<CanFrame, kTrackerCanFrames> encode_tracker_can(const TrackerMessage& m, std::uint32_t base_id) noexcept;

class TrackerCanAssembler {
 public:
  struct Counters {
    std::uint64_t frames = 0;       // frames offered
    std::uint64_t results = 0;      // complete, valid sets delivered
    std::uint64_t bad_length = 0;   // DLC other than 8, FD, extended or remote frames
    std::uint64_t bad_crc = 0;
    std::uint64_t bad_content = 0;  // CRC right but tracker id not 1|2 or reserved bytes set
    std::uint64_t incomplete = 0;   // sets abandoned: a new counter (or a repeated frame) came first
  };

  explicit TrackerCanAssembler(std::uint32_t base_id) : base_(base_id) {}
  // A frame whose ID is base_id + 0..3 (anything else is not this tracker's and returns false
  // uncounted); true when it completes a valid set (then `out` holds it).
  bool push(const CanFrame& f, TrackerMessage& out) noexcept;
  bool owns(std::uint32_t id) const { return id >= base_ && id < base_ + kTrackerCanFrames; }
  const Counters& counters() const { return c_; }

 private:
  bool complete(TrackerMessage& out) noexcept;

  std::uint32_t base_;
  std::uint8_t counter_ = 0;
  unsigned have_ = 0;  // bit i: frame +i of the current set
  std::array<std::array<std::uint8_t, 8>, kTrackerCanFrames> data_{};
  Counters c_;
};

}  // namespace orientd::io
