// The CAN output codec and the can-utils text format: round trips, resolution, and rejection of
// every kind of damaged set.
#include <gtest/gtest.h>

#include "io/bit_field.hpp"
#include "io/block_set.hpp"
#include "io/can_frame.hpp"
#include "io/crc16.hpp"
#include "io/output_codec.hpp"

using namespace orientd;
using namespace orientd::io;

namespace {

EstimatorOutput sample_output() {
  EstimatorOutput o;
  o.t = Timestamp::from_ns(123456789012345000);  // µs on the wire
  o.q_inertial_from_body = quat_wxyz(0.5, -0.5, 0.5, -0.5) * exp_rotvec(Vec3(1e-5, -2e-5, 3e-6));
  o.omega_body_rad_s = Vec3(0.0261799, -1.234e-5, 7.5e-4);  // 1.5 °/s on x
  o.source = OutputSource::kPredict;
  o.window = 17;
  o.flags = kFlagTracker1Valid | kFlagTracker2Valid | kFlagOffsetCalibrated;
  o.epoch_age = Duration::from_ms(1830);
  o.sigma_attitude_rad = Vec3(1.26, 0.04, 12.3) * kRadPerArcsec;  // 0.04″: stated, below one count
  o.sigma_rate_rad_s = Vec3(0.57, 60.0, 0.0) * kRadPerArcsec;      // 60 ″/s saturates; 0: not stated
  return o;
}

}  // namespace

TEST(Crc16, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const std::uint8_t*>(s), 9), 0x29B1);
}

TEST(CanText, RoundTripsClassicExtendedAndFd) {
  for (const char* text : {"123#DEADBEEF", "7FF#", "000#0011223344556677", "1ABCDEF0#01", "180##1" "00112233445566778899AABB"}) {
    CanFrame f;
    ASSERT_TRUE(parse_can_text(text, f)) << text;
    EXPECT_EQ(to_can_text(f), text);
  }
}

TEST(CanText, RejectsMalformed) {
  CanFrame f;
  for (const char* text : {"", "#", "12#00", "1234#00", "800#00", "123#0", "123#GG", "123#001122334455667788",
                           "123##", "123##1001122334455667788", "2000000000#00", "123 #00"})
    EXPECT_FALSE(parse_can_text(text, f)) << text;
}

TEST(OutputCodec, ClassicRoundTripAtTheStatedResolution) {
  const EstimatorOutput o = sample_output();
  const OutputCodecConfig cfg{0x180, false};
  const OutputFrames fr = encode_output(o, 42, cfg);
  ASSERT_EQ(fr.count, 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(fr.frames[i].id, 0x180u + i);
    EXPECT_EQ(fr.frames[i].len, 8);
    EXPECT_EQ(fr.frames[i].data[0], 42);
  }
  const auto d = decode_output(std::span(fr.frames.data(), fr.count), cfg);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->counter, 42);
  EXPECT_EQ(d->output.t, o.t);
  EXPECT_LT(angle_between(d->output.q_inertial_from_body, o.q_inertial_from_body) / kRadPerArcsec, 0.01);
  EXPECT_LE((d->output.omega_body_rad_s - o.omega_body_rad_s).cwiseAbs().maxCoeff() / kRadPerArcsec, 0.0025 + 1e-9);
  EXPECT_EQ(d->output.source, o.source);
  EXPECT_EQ(d->output.window, 17);
  EXPECT_EQ(d->output.flags, o.flags);
  EXPECT_EQ(d->output.epoch_age, Duration::from_ms(1800));
  const Vec3 sa = d->output.sigma_attitude_rad / kRadPerArcsec, sr = d->output.sigma_rate_rad_s / kRadPerArcsec;
  EXPECT_NEAR(sa.x(), 1.3, 1e-9);
  EXPECT_NEAR(sa.y(), 0.1, 1e-9);  // at least one count: "stated", not "not stated"
  EXPECT_NEAR(sa.z(), 12.3, 1e-9);
  EXPECT_NEAR(sr.x(), 0.6, 1e-9);
  EXPECT_NEAR(sr.y(), 51.1, 1e-9);  // saturated
  EXPECT_EQ(sr.z(), 0.0);
}

TEST(OutputCodec, FdRoundTrip) {
  const OutputCodecConfig cfg{0x200, true};
  const OutputFrames fr = encode_output(sample_output(), 7, cfg);
  ASSERT_EQ(fr.count, 1u);
  EXPECT_TRUE(fr.frames[0].fd);
  EXPECT_EQ(fr.frames[0].len, 48);
  const auto d = decode_output(std::span(fr.frames.data(), 1), cfg);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->output.t, sample_output().t);
  EXPECT_NEAR(d->output.sigma_attitude_rad.z() / kRadPerArcsec, 12.3, 1e-9);
}

TEST(OutputCodec, FramesInAnyOrderThroughTheTextFormat) {
  const OutputCodecConfig cfg{0x180, false};
  const OutputFrames fr = encode_output(sample_output(), 3, cfg);
  std::vector<CanFrame> back;
  for (std::size_t i = 7; i-- > 0;) {
    CanFrame f;
    ASSERT_TRUE(parse_can_text(to_can_text(fr.frames[i]), f));
    back.push_back(f);
  }
  EXPECT_TRUE(decode_output(back, cfg));
}

TEST(OutputCodec, RejectsDamagedSets) {
  const OutputCodecConfig cfg{0x180, false};
  const OutputFrames fr = encode_output(sample_output(), 9, cfg);
  std::vector<CanFrame> good(fr.frames.begin(), fr.frames.end());
  ASSERT_TRUE(decode_output(good, cfg));
  for (std::size_t i = 0; i < 7; ++i)
    for (std::size_t byte = 0; byte < 8; ++byte) {
      auto bad = good;
      bad[i].data[byte] ^= 0x10;  // any single flipped bit: counter mismatch or CRC failure
      EXPECT_FALSE(decode_output(bad, cfg)) << "frame " << i << " byte " << byte;
    }
  auto missing = good;
  missing.pop_back();
  EXPECT_FALSE(decode_output(missing, cfg));
  auto dup = good;
  dup[6] = dup[5];
  EXPECT_FALSE(decode_output(dup, cfg));
  auto shortf = good;
  shortf[2].len = 7;
  EXPECT_FALSE(decode_output(shortf, cfg));
  auto wrong_id = good;
  wrong_id[0].id = 0x17F;
  EXPECT_FALSE(decode_output(wrong_id, cfg));
}

// A set that is whole (its CRC right) but whose 56-bit time tag, in µs, does not fit an int64 in
// ns: not a time this codec writes, so it is refused rather than multiplied (can_fuzz found the
// signed overflow; tests/fuzz/corpus/can/output-time-overflow). The largest tag that fits still
// decodes.
TEST(OutputCodec, RejectsATimeTagBeyondTheTimeline) {
  const OutputCodecConfig cfg{0x180, false};
  const OutputFrames fr = encode_output(sample_output(), 9, cfg);
  std::vector<CanFrame> good(fr.frames.begin(), fr.frames.end());
  Blocks<6> b{};
  std::uint8_t counter = 0;
  ASSERT_TRUE(unframe_block_set(std::span<const CanFrame>(good), cfg.base_id, cfg.fd, b, counter));
  auto with_tag = [&](std::uint64_t t_us) {
    Blocks<6> blocks = b;
    put_bits(blocks[0].data(), 0, 56, t_us);
    std::vector<CanFrame> frames(7);
    frame_block_set(blocks, counter, cfg.base_id, cfg.fd, frames.data());
    return decode_output(frames, cfg);
  };
  const std::uint64_t last_us = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 1000);
  const auto last = with_tag(last_us);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->output.t.ns(), static_cast<std::int64_t>(last_us) * 1000);
  EXPECT_FALSE(with_tag(last_us + 1));
  EXPECT_FALSE(with_tag((std::uint64_t{1} << 56) - 1));
}

TEST(OutputCodec, NonFiniteAndOutOfRangeValuesSaturateInsteadOfTrapping) {
  EstimatorOutput o = sample_output();
  o.omega_body_rad_s = Vec3(std::numeric_limits<double>::quiet_NaN(), 1e9, -1e9);
  o.window = 1000;
  o.epoch_age = Duration::from_s(-5);
  o.sigma_attitude_rad = Vec3(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -1.0);
  const OutputCodecConfig cfg{0x180, false};
  const OutputFrames fr = encode_output(o, 0, cfg);
  const auto d = decode_output(std::span(fr.frames.data(), fr.count), cfg);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->output.omega_body_rad_s.x(), 0.0);
  EXPECT_GT(d->output.omega_body_rad_s.y(), 0.0);
  EXPECT_LT(d->output.omega_body_rad_s.z(), 0.0);
  EXPECT_EQ(d->output.window, 255);
  EXPECT_EQ(d->output.epoch_age, Duration{});
  EXPECT_NEAR(d->output.sigma_attitude_rad.x() / kRadPerArcsec, 51.1, 1e-9);  // NaN: do not trust
  EXPECT_NEAR(d->output.sigma_attitude_rad.y() / kRadPerArcsec, 51.1, 1e-9);
  EXPECT_EQ(d->output.sigma_attitude_rad.z(), 0.0);
}
