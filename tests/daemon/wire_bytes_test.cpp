// Every binary format orientd writes, byte for byte against bytes written down here: the output
// set (classic and FD), the 1 Hz housekeeping set (classic and FD), the flight computer's command
// and time-sync frames, a tracker's serial frame and its CAN frames, and the state file. The
// inputs are exact binary fractions (no libm on the way), so the same bytes must come out on
// every architecture: this test runs on x86-64 and, under qemu-aarch64, on arm64 (preset arm64),
// which is how byte order, alignment and type sizes are checked.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "daemon/services/state_file.hpp"
#include "io/can_frame.hpp"
#include "io/command_codec.hpp"
#include "io/housekeeping_codec.hpp"
#include "io/output_codec.hpp"
#include "io/tracker_can.hpp"
#include "io/tracker_protocol.hpp"

namespace orientd {
namespace {

template <class Frames>
std::string text(const Frames& f) {
  std::string s;
  for (std::size_t i = 0; i < f.count; ++i) s += io::to_can_text(f.frames[i]) + "\n";
  return s;
}

EstimatorOutput sample_output() {
  EstimatorOutput o;
  o.t = Timestamp::from_ns(123456789012345678);
  o.q_inertial_from_body = quat_wxyz(0.5, -0.5, 0.5, 0.5);
  o.omega_body_rad_s = Vec3(0.015625, -0.00390625, 0.0009765625);
  o.source = OutputSource::kPredict;
  o.window = 7;
  o.flags = kFlagTracker1Valid | kFlagTracker2Valid | kFlagOffsetCalibrated;
  o.epoch_age = Duration::from_ms(1250);
  o.sigma_attitude_rad = Vec3(1.5, 2.25, 3.125) * kRadPerArcsec;
  o.sigma_rate_rad_s = Vec3(0.75, 0.5, 4.0) * kRadPerArcsec;
  return o;
}

io::HousekeepingValues sample_housekeeping() {
  io::HousekeepingValues v;
  v.health = 0x41;
  v.mode = 2;
  v.uptime_s = 86400 * 3 + 17;
  v.last_source = 1;
  v.tracker_state = {io::TrackerState::kValid, io::TrackerState::kFlaggedInvalid};
  v.tracker_age_ds = {7, 255};
  v.window = 9;
  v.lambda_updates = 513;
  v.missed_edges = 1025, v.deadline_misses = 3, v.ring_drops = 65535;
  v.trigger_timeouts = 200;
  v.tracker_frames_rejected = 4097, v.tracker_results_rejected = 2, v.can_rx_rejected = 300;
  v.can_tx_failures = 5;
  v.sensor[0] = {0.5, -12.25, 3, 1};
  v.sensor[1] = {-1.75, 100.0, 65535, 2};
  v.sensor[2] = {0.0, 0.125, 0, 0};
  v.lambda_rotvec_arcsec = {12.5, -0.25, 3276.5};
  return v;
}

io::TrackerMessage sample_tracker() {
  io::TrackerMessage m;
  m.tracker_id = 2;
  m.sequence = 201;
  m.status = io::kTrackerStatusValid;
  m.stars = 31;
  m.t_exposure_tracker_ns = 0x00123456789ABCDEull;
  m.q = {0.5, -0.5, 0.25, -0.625};  // not unit: the codec carries what it is given
  return m;
}

TEST(WireBytes, OutputSetClassicAndFd) {
  const EstimatorOutput o = sample_output();
  EXPECT_EQ(text(io::encode_output(o, 42, {0x180, false})), "180#2A79DF0D86487000\n"
            "181#2A000000020000E0\n"
            "182#2A00000002000020\n"
            "183#2AE2D50980A8D8FF\n"
            "184#2A5E9D001007070C\n"
            "185#2A0F2E7C40500005\n"
            "186#2ADA7A0000000000\n");
  EXPECT_EQ(text(io::encode_output(o, 42, {0x180, true})), "180##12A79DF0D86487000000000020000E000000002000020E2D50980A8D8FF5E9D001007070C0F2E7C40500005DA7A000000\n");
}

TEST(WireBytes, HousekeepingSetClassicAndFd) {
  const io::HousekeepingValues v = sample_housekeeping();
  EXPECT_EQ(text(io::encode_housekeeping(v, 7, 0x1B0, false)), "1B0#07410291F4030001\n"
            "1B1#07010702FF090102\n"
            "1B2#0701040300FFFFC8\n"
            "1B3#07011002002C0105\n"
            "1B4#07320000F4FF3F04\n"
            "1B5#0751FFFF6400F00B\n"
            "1B6#0700000000000000\n"
            "1B7#077D00FDFFFD7F00\n"
            "1B8#0765E50000000000\n");
  EXPECT_EQ(text(io::encode_housekeeping(v, 7, 0x1B0, true)), "1B0##107410291F4030001010702FF09010201040300FFFFC8011002002C0105320000F4FF3F0451FFFF6400F00B000000000000007D00FDFFFD7F0065E50000000000\n");
}

TEST(WireBytes, CommandAndTimeSyncFrames) {
  const io::InputCodecConfig cc;
  io::Command lambda{9, io::CommandCode::kLambdaXY, {-1234, 32767}};
  io::Command mode{10, io::CommandCode::kSelectMode, {}};
  mode.mode = io::TrackerMode::kTracker2Only;
  const std::string got = io::to_can_text(io::encode_command(lambda, cc)) + "\n" + io::to_can_text(io::encode_command(mode, cc)) + "\n" +
                          io::to_can_text(io::encode_time_sync({11, 0x00FEDCBA9876ull}, cc)) + "\n";
  EXPECT_EQ(got, "190#09022EFBFF7F4108\n"
            "190#0A04020000007CEC\n"
            "191#0B7698BADCFE4839\n");
}

TEST(WireBytes, TrackerSerialAndCanFrames) {
  const io::TrackerMessage m = sample_tracker();
  std::uint8_t serial[io::kTrackerFrameBytes];
  io::encode_tracker_frame(m, serial);
  std::string hex;
  for (const std::uint8_t b : serial) {
    char h[3];
    std::snprintf(h, sizeof h, "%02X", b);
    hex += h;
  }
  EXPECT_EQ(hex, "A55A200102C901DEBC9A785634120000000040000000C000000020000000B01F0000002FF2");
  std::string can;
  for (const io::CanFrame& f : io::encode_tracker_can(m, 0x300)) can += io::to_can_text(f) + "\n";
  EXPECT_EQ(can, "300#C9DEBC9A78563412\n"
            "301#C9000000040000C0\n"
            "302#C9000000020000B0\n"
            "303#C9011F020000F6AA\n");
}

TEST(WireBytes, StateFile) {
  PersistentState s;
  for (int i = 0; i < 3; ++i) {
    s.calibration.params.scale_per_rad_s[i] = 1000.0 + 0.125 * i;
    s.calibration.params.offset[i] = -0.5 + 0.0625 * i;
    s.calibration.offset_updates[i] = 10u + static_cast<unsigned>(i);
    s.calibration.scale_updates[i] = 3u * static_cast<unsigned>(i);
  }
  s.lambda = quat_wxyz(0.5, 0.5, -0.5, 0.5);
  s.calibration.rate_noise.variance_ratio = {1.5, 1.0, 0.75};
  s.calibration.rate_noise.measured_s = 1000.0;
  EXPECT_EQ(encode_state(s, 0xDEADBEEFu), "orientd-state 2\n"
            "ground deadbeef\n"
            "k 1000 1000.125 1000.25\n"
            "b -0.5 -0.4375 -0.375\n"
            "offset_updates 10 11 12\n"
            "scale_updates 0 3 6\n"
            "lambda 0.5 0.5 -0.5 0.5\n"
            "rate_noise 1.5 1 0.75 1000\n"
            "crc32 531ce428\n");
}

}  // namespace
}  // namespace orientd
