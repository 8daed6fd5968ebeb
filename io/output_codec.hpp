// The 10 Hz output set to the flight computer: one estimator output as CAN frames and back.
// Pure (no socket). Layout (docs/can-interface.md, docs/orientd.dbc), Intel (little-endian) bit
// order, no signal crossing a frame boundary so a DBC describes every field:
//   classic CAN, seven 8-byte frames at IDs base+0 .. base+6, byte 0 of each = the set's counter:
//     base+0  time tag          u56  µs on the daemon's timeline (the scheduled send instant t_j)
//     base+1  q0, q1            i28 each, 2^-26 per count (q_inertial_from_body, Hamilton, scalar first)
//     base+2  q2, q3            i28 each, 2^-26
//     base+3  ω x, ω y          i28 each, 0.005 ″/s per count (body frame)
//     base+4  ω z i28 0.005 ″/s; source u4 (0 none, 1 predict, 2 gyro, 3 single); window M u8;
//             flags u8 (OutputFlag bits 0..7); epoch age u8 (0.1 s, 255 = ≥ 25.5 s)
//     base+5  the estimator's 1σ: attitude x, y, z u9 each, 0.1″; rate x, y, z u9 each, 0.1 ″/s
//             (body axes; 0 = not stated, 511 = 51.1 or more); bits 54..55 zero
//     base+6  CRC-16/CCITT-FALSE u16 over the counter byte and bytes 1..7 of base+0..base+5
//   CAN FD, one 48-byte frame at the base ID: byte 0 the counter, bytes 1..42 the six 7-byte
//   blocks above in order, bytes 43..44 the CRC (same coverage), the rest zero.
// Resolution: 0.006″ for the attitude, 0.005 ″/s for the rate; ±186 °/s range.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "io/can_frame.hpp"
#include "pipeline/samples.hpp"

namespace orientd::io {

inline constexpr std::size_t kOutputClassicFrames = 7;
inline constexpr double kOutputQuatLsb = 1.0 / 67108864.0;  // 2^-26
inline constexpr double kOutputRateLsbArcsecS = 0.005;
inline constexpr double kOutputSigmaLsb = 0.1;  // ″ for the attitude 1σ, ″/s for the rate 1σ
inline constexpr unsigned kOutputSigmaMax = 511;  // 9 bits: 51.1 or more

struct OutputCodecConfig {
  std::uint32_t base_id = 0x180;
  bool fd = false;
};

// Frames of one output set; count is 7 (classic) or 1 (FD).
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
