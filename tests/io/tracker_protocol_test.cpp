// The tracker serial protocol: frame layout and CRC, round trip at full resolution, and the
// stream parser against what a real line delivers: arbitrary splits, noise, false sync words,
// lost and corrupted bytes, wrong lengths, frames with unknown content.
#include "io/tracker_protocol.hpp"

#include <gtest/gtest.h>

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
  m.stars = 17;
  m.t_exposure_tracker_ns = 0x0123456789ABCDEFull + seq;
  const double n = std::sqrt(0.5 * 0.5 + 0.1 * 0.1 + 0.7 * 0.7 + 0.3 * 0.3);
  m.q = {0.5 / n, -0.1 / n, 0.7 / n, -0.3 / n};
  return m;
}

std::vector<std::uint8_t> frame(const TrackerMessage& m) {
  std::vector<std::uint8_t> f(kTrackerFrameBytes);
  encode_tracker_frame(m, f.data());
  return f;
}

std::vector<TrackerMessage> parse(TrackerStreamParser& p, const std::vector<std::uint8_t>& bytes) {
  std::vector<TrackerMessage> out;
  TrackerMessage m;
  for (const auto b : bytes)
    if (p.push(b, m)) out.push_back(m);
  return out;
}

TEST(TrackerProtocol, LayoutAndCrc) {
  const auto f = frame(sample(2, 9));
  ASSERT_EQ(f.size(), 37u);
  EXPECT_EQ(f[0], 0xA5);
  EXPECT_EQ(f[1], 0x5A);
  EXPECT_EQ(f[2], 32);
  EXPECT_EQ(f[3], 0x01);  // type
  EXPECT_EQ(f[4], 2);     // tracker id
  EXPECT_EQ(f[5], 9);     // sequence
  EXPECT_EQ(f[7], 0xEF + 9);  // exposure time, least significant byte first
  const std::uint16_t crc = crc16_ccitt(f.data() + 2, 33);
  EXPECT_EQ(f[35], crc & 0xFF);
  EXPECT_EQ(f[36], crc >> 8);
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const std::uint8_t*>("123456789"), 9), 0x29B1);
}

TEST(TrackerProtocol, RoundTripAtFullResolution) {
  TrackerStreamParser p;
  const TrackerMessage in = sample(1, 200);
  const auto got = parse(p, frame(in));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].tracker_id, 1);
  EXPECT_EQ(got[0].sequence, 200);
  EXPECT_EQ(got[0].status, kTrackerStatusValid);
  EXPECT_EQ(got[0].stars, 17);
  EXPECT_EQ(got[0].t_exposure_tracker_ns, in.t_exposure_tracker_ns);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[0].q[i], in.q[i], 0.5 * kTrackerQuatLsb + 1e-15);
  // 2^-31 per LSB: about 1e-4 arcsec of rotation, far below a tracker's noise.
  EXPECT_LT(2.0 * kTrackerQuatLsb * 206264.8, 2e-4);
  EXPECT_EQ(p.counters().frames, 1u);
  EXPECT_EQ(p.counters().skipped_bytes, 0u);
}

TEST(TrackerProtocol, ExtremeQuaternionComponentsClampNotWrap) {
  TrackerMessage m = sample(1, 0);
  m.q = {1.0, -1.0, 0.0, 0.0};  // +1 is just outside the i32 range: it clamps to 1 - 2^-31
  TrackerStreamParser p;
  const auto got = parse(p, frame(m));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0].q[0], 1.0, 1e-9);
  EXPECT_EQ(got[0].q[1], -1.0);
}

TEST(TrackerProtocol, NoiseFalseSyncAndSplitsAreSurvived) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> stream;
  std::size_t noise = 0;
  for (int k = 0; k < 200; ++k) {
    // Noise between frames, including sync-looking bytes and a complete false header.
    const int n = static_cast<int>(rng() % 20);
    for (int i = 0; i < n; ++i) stream.push_back(static_cast<std::uint8_t>(rng()));
    if (k % 7 == 0) stream.insert(stream.end(), {0xA5, 0x5A, 32, 0x01, 0x02}), noise += 5;
    noise += static_cast<std::size_t>(n);
    const auto f = frame(sample(static_cast<std::uint8_t>(1 + k % 2), static_cast<std::uint8_t>(k)));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  TrackerStreamParser p;
  const auto got = parse(p, stream);
  // Every frame is recovered, in order: noise may swallow a frame only by forming a valid CRC,
  // which these seeds do not.
  ASSERT_EQ(got.size(), 200u);
  for (int k = 0; k < 200; ++k) EXPECT_EQ(got[static_cast<std::size_t>(k)].sequence, static_cast<std::uint8_t>(k));
  EXPECT_GT(p.counters().skipped_bytes + p.counters().bad_crc + p.counters().bad_length, 0u);
}

TEST(TrackerProtocol, CorruptedAndTruncatedFramesAreCountedNotDelivered) {
  TrackerStreamParser p;
  auto bad_crc = frame(sample(1, 1));
  bad_crc[20] ^= 0x10;
  auto truncated = frame(sample(1, 2));
  truncated.resize(20);  // a lost tail: the next frame's sync must still be found
  auto wrong_len = frame(sample(1, 3));
  wrong_len[2] = 31;
  std::vector<std::uint8_t> s;
  for (const auto* v : {&bad_crc, &truncated, &wrong_len}) s.insert(s.end(), v->begin(), v->end());
  const auto good = frame(sample(2, 4));
  s.insert(s.end(), good.begin(), good.end());
  const auto got = parse(p, s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].sequence, 4);
  EXPECT_GE(p.counters().bad_crc, 1u);
  EXPECT_GE(p.counters().bad_length, 1u);
}

TEST(TrackerProtocol, UnknownContentWithValidCrcIsRejected) {
  for (int field : {0, 1, 29}) {  // type, tracker id, reserved
    auto f = frame(sample(1, 5));
    f[3 + static_cast<std::size_t>(field)] = field == 1 ? 3 : 0x7F;
    const std::uint16_t crc = crc16_ccitt(f.data() + 2, 33);
    f[35] = static_cast<std::uint8_t>(crc & 0xFF);
    f[36] = static_cast<std::uint8_t>(crc >> 8);
    TrackerStreamParser p;
    EXPECT_TRUE(parse(p, f).empty()) << "field " << field;
    EXPECT_EQ(p.counters().bad_content, 1u);
    // The parser is not stuck: the next good frame comes through.
    EXPECT_EQ(parse(p, frame(sample(2, 6))).size(), 1u);
  }
}

TEST(TrackerProtocol, ByteByByteGarbageNeverDeliversOrStalls) {
  std::mt19937 rng(11);
  TrackerStreamParser p;
  TrackerMessage m;
  std::uint64_t delivered = 0;
  for (int i = 0; i < 200000; ++i) delivered += p.push(static_cast<std::uint8_t>(rng()), m) ? 1 : 0;
  EXPECT_EQ(delivered, 0u);  // a random 16-bit CRC match, type, id and reserved bytes: none in 200 k bytes
  EXPECT_EQ(parse(p, frame(sample(1, 1))).size() + parse(p, frame(sample(1, 2))).size(), 2u);
}

}  // namespace
}  // namespace orientd::io
