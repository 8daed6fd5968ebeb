// The 1 Hz housekeeping set to the flight computer (docs/can-interface.md, docs/orientd.dbc):
// health, mode, tracker state, loss counters and the calibration in use. Pure (no socket).
// Intel byte order; each frame's byte 0 is the set's counter; no signal crosses a frame.
//   classic CAN, nine 8-byte frames at can.housekeeping_base_id + 0 .. 8:
//     +0  health u8 (HealthBit) | mode u8 (TrackerMode) | uptime u32 s | last output source u8
//     +1  tracker 1 state u8, age u8 (0.1 s, 255 = ≥ 25.5 s) | tracker 2 state u8, age u8 |
//         window M u8 | Λ updates u16 (mod 2^16)
//     +2  missed edges u16 | deadline misses u16 | ring drops u16 (all rings) | trigger timeouts u8
//     +3  tracker frames rejected u16 (link: bad frames, skipped bytes count as one per read) |
//         tracker results rejected by the estimator u16 | CAN input frames rejected u16 |
//         CAN transmit failures u8        (all counters modulo their width: take differences)
//     +4..+6  rate sensor 1..3: offset correction i24 (0.01 ″/s, body-rate equivalent b/k minus
//         the ground value's) | scale-factor correction i20 (ppm: k / k_ground - 1) |
//         offset updates u6 | scale updates u6 (both saturate at 63)
//     +7  Λ correction from the ground Λ, rotation vector X, Y, Z i16 each (0.1 ″)
//     +8  CRC-16/CCITT-FALSE u16 over the counter byte and bytes 1..7 of +0 .. +7
//   CAN FD, one 64-byte frame at the base ID: byte 0 counter, bytes 1..56 the eight 7-byte
//   blocks above in order, bytes 57..58 the CRC (same coverage), the rest zero.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "io/can_frame.hpp"

namespace orientd::io {

inline constexpr std::size_t kHousekeepingClassicFrames = 9;

enum HealthBit : std::uint8_t {
  kHealthOk = 1u << 0,           // the daemon's aggregate "healthy" (what the watchdog uses)
  kHealthTriggerLost = 1u << 1,  // no trigger edge within gpio.timeout_s
  kHealthThreadSilent = 1u << 2, // a real-time thread stopped or missed its heartbeat
  kHealthTimeSynced = 1u << 3,   // a time sync was received: output time tags on the FC's clock
  kHealthPersistFailing = 1u << 4,  // the last calibration save failed
  kHealthCanErrorPassive = 1u << 5, // the CAN controller reported error-passive (or worse) and not yet recovery
  kHealthCanBusOff = 1u << 6,       // the CAN controller reported bus-off and not yet a restart
};

enum class TrackerState : std::uint8_t { kNone = 0, kValid = 1, kFlaggedInvalid = 2, kSilent = 3 };

struct SensorCalibrationHk {
  double offset_arcsec_s = 0;  // rate-equivalent offset correction against the ground value
  double scale_ppm = 0;        // k / k_ground - 1, in ppm
  unsigned offset_updates = 0, scale_updates = 0;
};

struct HousekeepingValues {
  std::uint8_t health = 0;          // HealthBit
  std::uint8_t mode = 0;            // TrackerMode (io/command_codec.hpp)
  std::uint32_t uptime_s = 0;
  std::uint8_t last_source = 0;     // OutputSource of the last output set
  std::array<TrackerState, 2> tracker_state{};
  std::array<std::uint8_t, 2> tracker_age_ds{};  // 0.1 s, 255 = ≥ 25.5 s or never
  std::uint8_t window = 0;
  std::uint16_t lambda_updates = 0;
  std::uint16_t missed_edges = 0, deadline_misses = 0, ring_drops = 0;
  std::uint8_t trigger_timeouts = 0;
  std::uint16_t tracker_frames_rejected = 0, tracker_results_rejected = 0, can_rx_rejected = 0;
  std::uint8_t can_tx_failures = 0;
  std::array<SensorCalibrationHk, 3> sensor{};
  std::array<double, 3> lambda_rotvec_arcsec{};
};

struct HousekeepingFrames {
  std::array<CanFrame, kHousekeepingClassicFrames> frames{};
  std::size_t count = 0;  // 9 (classic) or 1 (FD)
};

HousekeepingFrames encode_housekeeping(const HousekeepingValues& v, std::uint8_t counter, std::uint32_t base_id, bool fd) noexcept;

struct DecodedHousekeeping {
  std::uint8_t counter = 0;
  HousekeepingValues values{};
};

// One complete set (9 classic frames in any order, or 1 FD frame); nothing when an ID, a length,
// a counter, the CRC or a reserved bit is wrong.
std::optional<DecodedHousekeeping> decode_housekeeping(std::span<const CanFrame> frames, std::uint32_t base_id, bool fd) noexcept;

}  // namespace orientd::io
