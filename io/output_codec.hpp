// The 10 Hz output set to the flight computer: one estimator output as CAN frames and back.
// Pure (no socket). Layout (docs/can-interface.md, docs/orientd.dbc): a 42-byte PDU
//   0..7   time tag, uint64 ns on the daemon's timeline (the scheduled send instant t_j)
//   8..23  q0..q3 of q_inertial_from_body, int32 each, scale 2^-30 (resolution 0.0002″)
//   24..35 ω body x, y, z, int32 each, 0.001 ″/s
//   36     source (0 none, 1 predict, 2 gyro, 3 single)     37  window M
//   38     status flags (OutputFlag bits 0..7)               39  epoch age, 0.1 s (255 = ≥ 25.5 s)
//   40..41 CRC-16/CCITT-FALSE over the counter byte and PDU bytes 0..39, big-endian
// Classic CAN: six 8-byte frames, IDs base+0..base+5; byte 0 of each is the cycle counter shared
// by the six, bytes 1..7 carry PDU bytes 7i..7i+6. CAN FD: one 48-byte frame at the base ID,
// byte 0 the counter, bytes 1..42 the PDU, the rest zero. Multi-byte fields are little-endian.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "io/can_frame.hpp"
#include "pipeline/samples.hpp"

namespace orientd::io {

inline constexpr std::size_t kOutputPduBytes = 42;
inline constexpr std::size_t kOutputClassicFrames = 6;
inline constexpr double kOutputQuatScale = 1073741824.0;  // 2^30 counts per unit
inline constexpr double kOutputRateLsbArcsecS = 0.001;

struct OutputCodecConfig {
  std::uint32_t base_id = 0x180;
  bool fd = false;
};

// Frames of one output set; count is 6 (classic) or 1 (FD).
struct OutputFrames {
  std::array<CanFrame, kOutputClassicFrames> frames{};
  std::size_t count = 0;
};

OutputFrames encode_output(const EstimatorOutput& o, std::uint8_t counter, const OutputCodecConfig& cfg);

// The values an output set carries, decoded.
struct DecodedOutput {
  std::uint8_t counter = 0;
  EstimatorOutput output{};
};

// Decodes one complete set (6 classic frames in any order, or 1 FD frame). Nothing when an ID
// is wrong or missing, lengths are wrong, the counters differ, or the CRC fails.
std::optional<DecodedOutput> decode_output(std::span<const CanFrame> frames, const OutputCodecConfig& cfg);

}  // namespace orientd::io
