// Frames from the flight computer (docs/can-interface.md, docs/orientd.dbc): commands and time
// synchronisation, classic CAN, 8 bytes, Intel byte order. Pure: frames in, verdicts out.
//   can.command_id (default 0x190): byte 0 counter, byte 1 command, bytes 2..5 argument,
//     bytes 6..7 CRC-16/CCITT-FALSE over bytes 0..5 (LSB first)
//       0x01 reset calibration           argument zero
//       0x02 set Λ correction, X and Y   bytes 2..3, 4..5: i16, 0.1″ per count
//       0x03 set Λ correction, Z; apply  bytes 2..3: i16, 0.1″; bytes 4..5 zero. Applies the
//                                        rotation vector (X, Y, Z) to the ground Λ, only when the
//                                        0x02 frame came with the counter just before
//       0x04 select mode                 byte 2: TrackerMode 0..3; bytes 3..5 zero
//   can.time_sync_id (default 0x191): byte 0 counter, bytes 1..5 the flight computer's time
//     when it queued the frame, u40 µs (wraps every 12.7 days; unwrapped by the receiver),
//     bytes 6..7 CRC over bytes 0..5.
// A frame is accepted only on its ID, with length 8, a good CRC, a known command with its
// reserved bytes zero, and a counter newer than the last accepted one on that ID (CounterGate).
#pragma once

#include <array>
#include <cstdint>

#include "io/can_frame.hpp"

namespace orientd::io {

struct InputCodecConfig {
  std::uint32_t command_id = 0x190;
  std::uint32_t time_sync_id = 0x191;
};

enum class CommandCode : std::uint8_t { kResetCalibration = 0x01, kLambdaXY = 0x02, kLambdaZApply = 0x03, kSelectMode = 0x04 };

// Which star trackers the estimator uses (command 0x04; reported in the housekeeping set). A
// tracker left out (blinded by the Sun or Earth, or misbehaving) has its results dropped before
// the estimator, counted; kGyroOnly propagates on the rate sensors alone.
enum class TrackerMode : std::uint8_t { kBoth = 0, kTracker1Only = 1, kTracker2Only = 2, kGyroOnly = 3 };
inline constexpr std::uint8_t kTrackerModeCount = 4;
const char* to_string(TrackerMode m);
// Whether `mode` lets results of tracker 1|2 through.
constexpr bool mode_uses(TrackerMode mode, int tracker) {
  return mode == TrackerMode::kBoth || (mode == TrackerMode::kTracker1Only && tracker == 1) ||
         (mode == TrackerMode::kTracker2Only && tracker == 2);
}
inline constexpr double kLambdaLsbArcsec = 0.1;

struct Command {
  std::uint8_t counter = 0;
  CommandCode code = CommandCode::kResetCalibration;
  std::array<std::int16_t, 2> arg{};  // Λ correction counts (0.1″) for 0x02 (X, Y) and 0x03 (Z, -)
  TrackerMode mode = TrackerMode::kBoth;  // 0x04
};

struct TimeSync {
  std::uint8_t counter = 0;
  std::uint64_t fc_time_us_mod = 0;  // the flight computer's time, µs modulo 2^40
};

enum class InputVerdict : std::uint8_t {
  kCommand,
  kTimeSync,
  kOtherId,     // not one of the two IDs (or an extended / FD frame)
  kBadLength,   // DLC other than 8
  kBadCrc,
  kBadContent,  // unknown command or mode, reserved bytes set
};

struct DecodedInput {
  InputVerdict verdict = InputVerdict::kOtherId;
  Command command{};
  TimeSync sync{};
};

DecodedInput decode_input(const CanFrame& f, const InputCodecConfig& cfg) noexcept;
CanFrame encode_command(const Command& c, const InputCodecConfig& cfg) noexcept;
CanFrame encode_time_sync(const TimeSync& s, const InputCodecConfig& cfg) noexcept;

// Counter freshness per ID: the first frame is accepted; afterwards a counter is fresh when it
// is 1..127 ahead of the last accepted one (mod 256). A replayed or duplicated frame is stale.
class CounterGate {
 public:
  bool accept(std::uint8_t counter) noexcept {
    if (have_ && static_cast<std::uint8_t>(counter - last_) - 1u >= 127u) return false;
    have_ = true;
    last_ = counter;
    return true;
  }

 private:
  bool have_ = false;
  std::uint8_t last_ = 0;
};

// Unwraps the 40-bit time: each value taken as the nearest 2^40 µs lap to the previous one.
class FcTimeUnwrapper {
 public:
  std::uint64_t unwrap(std::uint64_t mod40) noexcept;

 private:
  bool have_ = false;
  std::uint64_t full_ = 0;
};

}  // namespace orientd::io
