// The star trackers' serial protocol (docs/tracker-protocol.md): one 37-byte frame per result,
//   sync A5 5A | length 32 | payload 32 | CRC-16/CCITT-FALSE over length and payload (LSB first)
// payload (little-endian): type 0x01, tracker id (1|2), sequence, status, exposure time on the
// tracker's clock (u64 ns), q0..q3 (i32, 2^-31 per LSB: inertial from star-tracker frame), number
// of stars, 3 reserved bytes (zero).
// TrackerStreamParser takes a byte stream as it comes off the line (any split, noise, lost
// bytes), resynchronises on the sync word and counts everything it throws away. Pure: no I/O,
// no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace orientd::io {

inline constexpr std::uint8_t kTrackerSync0 = 0xA5, kTrackerSync1 = 0x5A;
inline constexpr std::uint8_t kTrackerMsgAttitude = 0x01;
inline constexpr std::size_t kTrackerPayloadBytes = 32;
inline constexpr std::size_t kTrackerFrameBytes = 2 + 1 + kTrackerPayloadBytes + 2;  // 37
inline constexpr double kTrackerQuatLsb = 1.0 / 2147483648.0;                       // 2^-31

enum TrackerStatusBit : std::uint8_t {
  kTrackerStatusValid = 1u << 0,  // the tracker's own "attitude valid" flag
};

struct TrackerMessage {
  std::uint8_t tracker_id = 1;            // 1 or 2
  std::uint8_t sequence = 0;              // increments per result of this tracker
  std::uint8_t status = 0;                // TrackerStatusBit
  std::uint8_t stars = 0;                 // stars used in the solution
  std::uint64_t t_exposure_tracker_ns = 0;  // mid-exposure on the tracker's own clock
  std::array<double, 4> q{1, 0, 0, 0};    // q0 (scalar) .. q3, inertial from star-tracker frame
};

// Writes one frame (kTrackerFrameBytes) into `out`. q components are clamped to [-1, 1).
void encode_tracker_frame(const TrackerMessage& m, std::uint8_t* out);

class TrackerStreamParser {
 public:
  struct Counters {
    std::uint64_t frames = 0;         // valid frames delivered
    std::uint64_t skipped_bytes = 0;  // bytes outside any frame (noise, lost sync)
    std::uint64_t bad_length = 0;     // sync word followed by a length other than 32
    std::uint64_t bad_crc = 0;
    std::uint64_t bad_content = 0;    // CRC right but unknown type, tracker id not 1|2, reserved bytes set
  };

  // One byte off the line; true when it completes a valid frame (then `out` holds it).
  bool push(std::uint8_t byte, TrackerMessage& out) noexcept;
  const Counters& counters() const { return c_; }

 private:
  // Drops the first `n` buffered bytes as skipped and rescans the rest for a sync word.
  void resync(std::size_t n) noexcept;
  bool complete(TrackerMessage& out) noexcept;

  std::array<std::uint8_t, kTrackerFrameBytes> buf_{};
  std::size_t size_ = 0;
  Counters c_;
};

}  // namespace orientd::io
