// The 1 Hz housekeeping set: the documented layout of its status frame, round trips (classic
// and FD) at the fields' resolution, saturation, and every way a set is refused.
#include "io/housekeeping_codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace orientd::io {
namespace {

HousekeepingValues sample() {
  HousekeepingValues v;
  v.health = kHealthOk | kHealthTimeSynced;
  v.mode = 2;
  v.uptime_s = 0x01020304;
  v.last_source = 1;
  v.tracker_state = {TrackerState::kValid, TrackerState::kSilent};
  v.tracker_age_ds = {4, 255};
  v.window = 20;
  v.lambda_updates = 513;
  v.missed_edges = 7;
  v.deadline_misses = 65535;
  v.ring_drops = 3;
  v.trigger_timeouts = 2;
  v.tracker_frames_rejected = 11;
  v.tracker_results_rejected = 12;
  v.can_rx_rejected = 13;
  v.can_tx_failures = 14;
  v.sensor[0] = {-123.45, 2500, 20, 3};
  v.sensor[1] = {0.01, -1200, 63, 63};
  v.sensor[2] = {83886.07, 524287, 0, 0};
  v.lambda_rotvec_arcsec = {1.5, -20.3, 3276.7};
  return v;
}

void expect_equal(const HousekeepingValues& a, const HousekeepingValues& b) {
  EXPECT_EQ(a.health, b.health);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.uptime_s, b.uptime_s);
  EXPECT_EQ(a.last_source, b.last_source);
  EXPECT_EQ(a.tracker_state, b.tracker_state);
  EXPECT_EQ(a.tracker_age_ds, b.tracker_age_ds);
  EXPECT_EQ(a.window, b.window);
  EXPECT_EQ(a.lambda_updates, b.lambda_updates);
  EXPECT_EQ(a.missed_edges, b.missed_edges);
  EXPECT_EQ(a.deadline_misses, b.deadline_misses);
  EXPECT_EQ(a.ring_drops, b.ring_drops);
  EXPECT_EQ(a.trigger_timeouts, b.trigger_timeouts);
  EXPECT_EQ(a.tracker_frames_rejected, b.tracker_frames_rejected);
  EXPECT_EQ(a.tracker_results_rejected, b.tracker_results_rejected);
  EXPECT_EQ(a.can_rx_rejected, b.can_rx_rejected);
  EXPECT_EQ(a.can_tx_failures, b.can_tx_failures);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_NEAR(a.sensor[s].offset_arcsec_s, b.sensor[s].offset_arcsec_s, 0.005 + 1e-9) << s;
    EXPECT_NEAR(a.sensor[s].scale_ppm, b.sensor[s].scale_ppm, 0.5 + 1e-9) << s;
    EXPECT_EQ(a.sensor[s].offset_updates, b.sensor[s].offset_updates) << s;
    EXPECT_EQ(a.sensor[s].scale_updates, b.sensor[s].scale_updates) << s;
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(a.lambda_rotvec_arcsec[i], b.lambda_rotvec_arcsec[i], 0.05 + 1e-9);
}

TEST(HousekeepingCodec, StatusFrameLayout) {
  const HousekeepingFrames f = encode_housekeeping(sample(), 0x42, 0x1B0, false);
  ASSERT_EQ(f.count, kHousekeepingClassicFrames);
  // counter 42 | health 09 | mode 02 | uptime 04 03 02 01 | source 01
  EXPECT_EQ(to_can_text(f.frames[0]), "1B0#4209020403020101");
  // tracker 1 valid, 0.4 s | tracker 2 silent, 255 | M 20 | Λ updates 513 = 0x0201
  EXPECT_EQ(to_can_text(f.frames[1]), "1B1#42010403FF140102");
  EXPECT_EQ(f.frames[8].id, 0x1B8u);
  for (std::size_t k = 3; k < 8; ++k) EXPECT_EQ(f.frames[8].data[k], 0);
}

TEST(HousekeepingCodec, RoundTripsClassicInAnyOrderAndFd) {
  const HousekeepingValues v = sample();
  HousekeepingFrames f = encode_housekeeping(v, 7, 0x1B0, false);
  std::reverse(f.frames.begin(), f.frames.end());
  const auto d = decode_housekeeping(std::span(f.frames.data(), f.count), 0x1B0, false);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->counter, 7);
  expect_equal(d->values, v);
  const HousekeepingFrames g = encode_housekeeping(v, 8, 0x1B0, true);
  ASSERT_EQ(g.count, 1u);
  EXPECT_EQ(g.frames[0].len, 64);
  const auto e = decode_housekeeping(std::span(g.frames.data(), 1), 0x1B0, true);
  ASSERT_TRUE(e.has_value());
  expect_equal(e->values, v);
}

TEST(HousekeepingCodec, FieldsSaturateInsteadOfWrapping) {
  HousekeepingValues v = sample();
  v.sensor[0] = {1e9, -1e9, 1000, 64};
  v.lambda_rotvec_arcsec = {1e6, -1e6, 0};
  const HousekeepingFrames f = encode_housekeeping(v, 1, 0x1B0, false);
  const auto d = decode_housekeeping(std::span(f.frames.data(), f.count), 0x1B0, false);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->values.sensor[0].offset_arcsec_s, 83886.07, 1e-6);
  EXPECT_EQ(d->values.sensor[0].scale_ppm, -524288);
  EXPECT_EQ(d->values.sensor[0].offset_updates, 63u);
  EXPECT_EQ(d->values.sensor[0].scale_updates, 63u);
  EXPECT_NEAR(d->values.lambda_rotvec_arcsec[0], 3276.7, 1e-9);
  EXPECT_NEAR(d->values.lambda_rotvec_arcsec[1], -3276.8, 1e-9);
}

TEST(HousekeepingCodec, RefusesBrokenSets) {
  const HousekeepingFrames f = encode_housekeeping(sample(), 3, 0x1B0, false);
  std::vector<CanFrame> v(f.frames.begin(), f.frames.begin() + static_cast<long>(f.count));
  auto refused = [](std::vector<CanFrame> x) { return !decode_housekeeping(x, 0x1B0, false).has_value(); };
  EXPECT_FALSE(refused(v));
  EXPECT_TRUE(refused({v.begin(), v.end() - 1}));  // one missing
  auto mixed = v;
  mixed[4].data[0] = 4;                           // a frame of the next set
  EXPECT_TRUE(refused(mixed));
  auto flipped = v;
  flipped[5].data[3] ^= 1;                        // CRC fails
  EXPECT_TRUE(refused(flipped));
  auto reserved = v;
  reserved[8].data[5] = 1;                        // reserved byte set
  EXPECT_TRUE(refused(reserved));
  auto dup = v;
  dup[2] = dup[1];                                // the same frame twice
  EXPECT_TRUE(refused(dup));
}

}  // namespace
}  // namespace orientd::io
