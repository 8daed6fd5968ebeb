// Commands and time sync from the flight computer: round trips, every rejection (ID, length,
// CRC, content, counter freshness), and the 40-bit time unwrapping.
#include "io/command_codec.hpp"

#include "io/crc16.hpp"

#include <gtest/gtest.h>

namespace orientd::io {
namespace {

const InputCodecConfig kCfg{};

std::uint16_t crc16_ccitt_for_test(const CanFrame& f) { return crc16_ccitt(f.data.data(), 6); }

TEST(CommandCodec, RoundTrips) {
  const Command c{7, CommandCode::kLambdaXY, {-1234, 32767}};
  const CanFrame f = encode_command(c, kCfg);
  EXPECT_EQ(f.id, 0x190u);
  EXPECT_EQ(to_can_text(f).substr(0, 16), "190#07022EFBFF7F");  // counter, code, -1234, 32767 LSB first
  const DecodedInput d = decode_input(f, kCfg);
  ASSERT_EQ(d.verdict, InputVerdict::kCommand);
  EXPECT_EQ(d.command.counter, 7);
  EXPECT_EQ(d.command.code, CommandCode::kLambdaXY);
  EXPECT_EQ(d.command.arg[0], -1234);
  EXPECT_EQ(d.command.arg[1], 32767);
  const TimeSync s{200, (std::uint64_t{1} << 40) - 5};
  const DecodedInput t = decode_input(encode_time_sync(s, kCfg), kCfg);
  ASSERT_EQ(t.verdict, InputVerdict::kTimeSync);
  EXPECT_EQ(t.sync.counter, 200);
  EXPECT_EQ(t.sync.fc_time_us_mod, s.fc_time_us_mod);
}

TEST(CommandCodec, EveryRejection) {
  CanFrame f = encode_command({1, CommandCode::kResetCalibration, {}}, kCfg);
  EXPECT_EQ(decode_input(f, kCfg).verdict, InputVerdict::kCommand);
  CanFrame other = f;
  other.id = 0x192;
  EXPECT_EQ(decode_input(other, kCfg).verdict, InputVerdict::kOtherId);
  CanFrame ext = f;
  ext.extended = true;
  EXPECT_EQ(decode_input(ext, kCfg).verdict, InputVerdict::kOtherId);
  CanFrame shorter = f;
  shorter.len = 7;
  EXPECT_EQ(decode_input(shorter, kCfg).verdict, InputVerdict::kBadLength);
  CanFrame bad = f;
  bad.data[3] ^= 1;
  EXPECT_EQ(decode_input(bad, kCfg).verdict, InputVerdict::kBadCrc);
  // A known code with a non-zero reserved argument, and an unknown code, both with a good CRC.
  for (const std::uint8_t code : {std::uint8_t{0x01}, std::uint8_t{0x09}}) {
    CanFrame g = f;
    g.data[1] = code;
    g.data[5] = code == 0x01 ? 1 : 0;
    const std::uint16_t crc = crc16_ccitt_for_test(g);
    g.data[6] = static_cast<std::uint8_t>(crc & 0xFF);
    g.data[7] = static_cast<std::uint8_t>(crc >> 8);
    EXPECT_EQ(decode_input(g, kCfg).verdict, InputVerdict::kBadContent) << int(code);
  }
}

TEST(CommandCodec, CounterGateRefusesReplaysAndOldCounters) {
  CounterGate g;
  EXPECT_TRUE(g.accept(250));
  EXPECT_FALSE(g.accept(250));  // duplicate
  EXPECT_TRUE(g.accept(251));
  EXPECT_TRUE(g.accept(3));     // wrapped forward by 8
  EXPECT_FALSE(g.accept(251));  // replay of an old frame
  EXPECT_FALSE(g.accept(3 + 128));  // half a lap ahead: ambiguous, refused
  EXPECT_TRUE(g.accept(3 + 127));
}

TEST(CommandCodec, TimeUnwrapsAcrossTheFortyBitLap) {
  FcTimeUnwrapper u;
  const std::uint64_t lap = std::uint64_t{1} << 40;
  EXPECT_EQ(u.unwrap(lap - 1000), lap - 1000);
  EXPECT_EQ(u.unwrap(500), lap + 500);           // wrapped
  EXPECT_EQ(u.unwrap(1500), lap + 1500);
  EXPECT_EQ(u.unwrap(1200), lap + 1200);         // a little backwards stays in this lap
}

}  // namespace
}  // namespace orientd::io
