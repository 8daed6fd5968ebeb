// The tracker CAN link: the four-frame layout (a fixed test vector in can-utils text), a round
// trip at full resolution, reassembly in any order, and every way a set is thrown away and
// counted: bad length, bad CRC, bad content, and sets cut short by a new counter or a repeat.
#include "io/tracker_can.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "io/crc16.hpp"

namespace orientd::io {
namespace {

TrackerMessage sample(std::uint8_t id, std::uint8_t seq) {
  TrackerMessage m;
  m.tracker_id = id;
  m.sequence = seq;
  m.status = kTrackerStatusValid;
  m.stars = 23;
  m.t_exposure_tracker_ns = 0x00123456789ABCDEull;
  const double n = std::sqrt(0.5 * 0.5 + 0.1 * 0.1 + 0.7 * 0.7 + 0.3 * 0.3);
  m.q = {0.5 / n, -0.1 / n, 0.7 / n, -0.3 / n};
  return m;
}

std::vector<TrackerMessage> feed(TrackerCanAssembler& a, const std::vector<CanFrame>& frames) {
  std::vector<TrackerMessage> out;
  TrackerMessage m;
  for (const auto& f : frames)
    if (a.push(f, m)) out.push_back(m);
  return out;
}

TEST(TrackerCan, LayoutMatchesTheDocumentedVector) {
  TrackerMessage m;
  m.tracker_id = 2;
  m.sequence = 0x11;
  m.status = 1;
  m.stars = 9;
  m.t_exposure_tracker_ns = 0x0102030405060708ull;  // the top byte does not fit 56 bits: dropped
  m.q = {1.0, 0.0, -0.5, 0.25};                      // 1.0 saturates to 2^27 - 1 counts
  const auto f = encode_tracker_can(m, 0x1A4);
  // Worked by hand from docs/tracker-protocol.md: Intel order, 28-bit fields, 2^-27 per count.
  EXPECT_EQ(to_can_text(f[0]), "1A4#1108070605040302");
  EXPECT_EQ(to_can_text(f[1]), "1A5#11FFFFFF07000000");
  EXPECT_EQ(to_can_text(f[2]), "1A6#110000000C000020");
  EXPECT_EQ(to_can_text(f[3]).substr(0, 16), "1A7#110109020000");
  // The CRC: CRC-16/CCITT-FALSE over the counter, bytes 1..7 of +0..+2 and 1..5 of +3.
  std::vector<std::uint8_t> covered = {0x11};
  for (int i = 0; i < 3; ++i) covered.insert(covered.end(), f[static_cast<std::size_t>(i)].data.begin() + 1, f[static_cast<std::size_t>(i)].data.begin() + 8);
  covered.insert(covered.end(), f[3].data.begin() + 1, f[3].data.begin() + 6);
  const std::uint16_t crc = crc16_ccitt(covered.data(), covered.size());
  EXPECT_EQ(f[3].data[6], crc & 0xFF);
  EXPECT_EQ(f[3].data[7], crc >> 8);
}

TEST(TrackerCan, RoundTripsInAnyOrder) {
  TrackerCanAssembler a(0x1A0);
  const TrackerMessage m = sample(1, 200);
  auto frames = encode_tracker_can(m, 0x1A0);
  std::vector<CanFrame> v(frames.begin(), frames.end());
  std::mt19937 rng(3);
  for (int round = 0; round < 10; ++round) {
    std::shuffle(v.begin(), v.end(), rng);
    const auto got = feed(a, v);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].tracker_id, 1);
    EXPECT_EQ(got[0].sequence, 200);
    EXPECT_EQ(got[0].stars, 23);
    EXPECT_EQ(got[0].status, kTrackerStatusValid);
    EXPECT_EQ(got[0].t_exposure_tracker_ns, m.t_exposure_tracker_ns);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(got[0].q[i], m.q[i], kTrackerCanQuatLsb / 2 + 1e-15);
  }
  EXPECT_EQ(a.counters().results, 10u);
  EXPECT_EQ(a.counters().incomplete, 0u);
}

TEST(TrackerCan, EveryRejectionIsCounted) {
  TrackerCanAssembler a(0x1A0);
  const auto good = encode_tracker_can(sample(1, 1), 0x1A0);
  // Not this tracker's IDs: ignored, uncounted.
  CanFrame other = good[0];
  other.id = 0x1A4;
  EXPECT_TRUE(feed(a, {other}).empty());
  EXPECT_EQ(a.counters().frames, 0u);
  // Wrong length.
  CanFrame shorter = good[1];
  shorter.len = 7;
  EXPECT_TRUE(feed(a, {shorter}).empty());
  EXPECT_EQ(a.counters().bad_length, 1u);
  // A corrupted byte: all four arrive, the CRC fails.
  auto bad = good;
  bad[2].data[4] ^= 0x40;
  EXPECT_TRUE(feed(a, {bad.begin(), bad.end()}).empty());
  EXPECT_EQ(a.counters().bad_crc, 1u);
  // CRC right but a tracker id of 3.
  TrackerMessage m3 = sample(3, 2);
  const auto id3 = encode_tracker_can(m3, 0x1A0);
  EXPECT_TRUE(feed(a, {id3.begin(), id3.end()}).empty());
  EXPECT_EQ(a.counters().bad_content, 1u);
  // A set cut short by the next one: counted incomplete, the next still delivered.
  const auto s4 = encode_tracker_can(sample(1, 4), 0x1A0), s5 = encode_tracker_can(sample(1, 5), 0x1A0);
  const auto got = feed(a, {s4[0], s4[1], s5[0], s5[1], s5[2], s5[3]});
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].sequence, 5);
  EXPECT_EQ(a.counters().incomplete, 1u);
  // A repeated frame within a set restarts it.
  const auto s6 = encode_tracker_can(sample(1, 6), 0x1A0);
  EXPECT_EQ(feed(a, {s6[0], s6[0], s6[1], s6[2], s6[3]}).size(), 1u);
  EXPECT_EQ(a.counters().incomplete, 2u);
}

TEST(TrackerCan, RandomFramesNeverYieldAnInvalidResult) {
  // Mutated frames on the tracker's IDs: whatever comes out passed the CRC, carries id 1|2 and
  // re-encodes to exactly the frames it was assembled from (the newest frame of each slot).
  TrackerCanAssembler a(0x1A0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), slot(0, 3);
  const auto seed_set = encode_tracker_can(sample(2, 9), 0x1A0);
  std::array<CanFrame, kTrackerCanFrames> newest = seed_set;
  int results = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto k = static_cast<std::size_t>(slot(rng));
    CanFrame f = seed_set[k];
    if (byte(rng) < 128) f.data[static_cast<std::size_t>(byte(rng) % 8)] = static_cast<std::uint8_t>(byte(rng));
    newest[k] = f;
    TrackerMessage m;
    if (!a.push(f, m)) continue;
    ++results;
    EXPECT_TRUE(m.tracker_id == 1 || m.tracker_id == 2);
    const auto again = encode_tracker_can(m, 0x1A0);
    for (std::size_t j = 0; j < kTrackerCanFrames; ++j)
      EXPECT_TRUE(again[j].len == newest[j].len && again[j].data == newest[j].data) << "frame " << j << " at " << i;
  }
  EXPECT_GT(results, 20) << "sets complete (62 with this seed): the check above must have run";
  EXPECT_EQ(a.counters().frames, 20000u);
}

}  // namespace
}  // namespace orientd::io
