// The ADS8688 driver against a model of the device behind a fake SPI transport: 32-bit frames,
// command in the first half, the conversion of the previously selected channel (or a register's
// value) in the second; reset, range registers, manual channel selection. Checks the frames the
// driver sends, the channel order of the pipelined reads, the code-to-mV conversion of every
// range, and the failures a real board shows (no device, wrong mode, transfer errors).
#include "io/ads8688.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace orientd::io {
namespace {

class FakeAds8688 final : public SpiTransport {
 public:
  std::array<double, 8> input_mv{};  // what is on each channel's pin
  std::array<std::uint8_t, 0x40> reg{};
  std::vector<std::uint16_t> commands;  // every command word seen
  bool fail = false;
  bool absent = false;  // MISO floats high: every bit reads 1

  bool transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t frame_bytes, std::size_t frames) noexcept override {
    if (fail || frame_bytes != 4) return false;
    for (std::size_t f = 0; f < frames; ++f) {
      const std::uint16_t cmd = static_cast<std::uint16_t>(tx[4 * f] << 8 | tx[4 * f + 1]);
      commands.push_back(cmd);
      std::uint16_t out = 0;
      const bool is_reg = (cmd & 0x8000) == 0 && cmd != 0;
      if (is_reg && (cmd & 0x100) == 0) out = static_cast<std::uint16_t>(reg[cmd >> 9] << 8);  // register read
      else out = convert(selected_);  // the conversion sampled as this frame began
      rx[4 * f] = rx[4 * f + 1] = 0;
      rx[4 * f + 2] = absent ? 0xFF : static_cast<std::uint8_t>(out >> 8);
      rx[4 * f + 3] = absent ? 0xFF : static_cast<std::uint8_t>(out);
      if (absent) rx[4 * f] = rx[4 * f + 1] = 0xFF;
      // The command takes effect at the end of the frame.
      if (cmd == ads8688::kReset) reg.fill(0), selected_ = 0;
      else if ((cmd & 0xC000) == 0xC000 && (cmd & 0x2000) == 0) selected_ = (cmd >> 10) & 7;
      else if (is_reg && (cmd & 0x100)) reg[cmd >> 9] = static_cast<std::uint8_t>(cmd);
    }
    return true;
  }

 private:
  std::uint16_t convert(int ch) const {
    const double v = input_mv[static_cast<std::size_t>(ch)];
    const std::uint8_t r = reg[static_cast<std::size_t>(ads8688::range_register(ch))];
    double code = 0;
    switch (r) {
      case 0x00: code = v / (2.5 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x01: code = v / (1.25 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x02: code = v / (0.625 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x05: code = v / (2.5 * 4096.0 / 65536.0); break;
      case 0x06: code = v / (1.25 * 4096.0 / 65536.0); break;
      default: code = 0;
    }
    return static_cast<std::uint16_t>(std::clamp(std::floor(code), 0.0, 65535.0));
  }
  int selected_ = 0;
};

TEST(Ads8688, InitResetsSetsAndVerifiesRanges) {
  FakeAds8688 dev;
  Ads8688 adc(dev);
  ASSERT_EQ(adc.init(Ads8688Range::kUnipolar5V12), "");
  ASSERT_GE(dev.commands.size(), 8u);
  EXPECT_EQ(dev.commands[0], 0x8500);                       // reset
  EXPECT_EQ(dev.commands[1], (0x05 << 9) | 0x100 | 0x06);   // channel 0 range
  EXPECT_EQ(dev.commands[2], (0x06 << 9) | 0x100 | 0x06);
  EXPECT_EQ(dev.commands[3], (0x07 << 9) | 0x100 | 0x06);
  EXPECT_EQ(dev.commands[4], 0x05 << 9);                    // read-backs
  EXPECT_EQ(dev.commands.back(), 0xC000);                   // channel 0 selected for the first read
  for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(dev.reg[static_cast<std::size_t>(0x05 + ch)], 0x06);
}

TEST(Ads8688, PipelinedReadsKeepChannelOrderAndResolution) {
  FakeAds8688 dev;
  Ads8688 adc(dev);
  ASSERT_EQ(adc.init(Ads8688Range::kUnipolar5V12), "");
  const double lsb_mv = 5120.0 / 65536.0;  // 78.125 µV
  for (int k = 0; k < 50; ++k) {
    dev.input_mv = {2500.0 + 3.1 * k, 2400.0 - 1.7 * k, 2600.0 + 0.01 * k, 4000, 4000, 4000, 4000, 4000};
    std::array<double, 3> mv{};
    ASSERT_TRUE(adc.read(mv));
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_LE(dev.input_mv[static_cast<std::size_t>(ch)] - mv[static_cast<std::size_t>(ch)], lsb_mv + 1e-9) << "sample " << k << " ch " << ch;
      EXPECT_GE(dev.input_mv[static_cast<std::size_t>(ch)] - mv[static_cast<std::size_t>(ch)], -1e-9);
    }
  }
  // Each read is three frames: select 1, select 2, select 0 (for the next sample).
  const std::size_t n = dev.commands.size();
  EXPECT_EQ(dev.commands[n - 3], 0xC400);
  EXPECT_EQ(dev.commands[n - 2], 0xC800);
  EXPECT_EQ(dev.commands[n - 1], 0xC000);
}

TEST(Ads8688, CodeToMillivoltsForEveryRange) {
  using ads8688::code_to_mv;
  EXPECT_DOUBLE_EQ(code_to_mv(0x8000, Ads8688Range::kBipolar10V24), 0.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0x0000, Ads8688Range::kBipolar10V24), -10240.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0xFFFF, Ads8688Range::kBipolar10V24), 10240.0 - 0.3125);
  EXPECT_DOUBLE_EQ(code_to_mv(0x0000, Ads8688Range::kBipolar5V12), -5120.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0x0000, Ads8688Range::kBipolar2V56), -2560.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0x8000, Ads8688Range::kUnipolar10V24), 5120.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0x8000, Ads8688Range::kUnipolar5V12), 2560.0);
  EXPECT_DOUBLE_EQ(code_to_mv(0x0001, Ads8688Range::kUnipolar5V12), 0.078125);
}

TEST(Ads8688, FailuresAreClearAtStartAndCountableAfter) {
  FakeAds8688 absent;
  absent.absent = true;
  Ads8688 a(absent);
  const std::string e = a.init(Ads8688Range::kUnipolar5V12);
  EXPECT_NE(e.find("reads back 0xFF instead of 0x06"), std::string::npos) << e;
  FakeAds8688 broken;
  broken.fail = true;
  Ads8688 b(broken);
  EXPECT_EQ(b.init(Ads8688Range::kBipolar10V24), "ADS8688: SPI transfer failed (reset)");
  FakeAds8688 dev;
  Ads8688 c(dev);
  ASSERT_EQ(c.init(Ads8688Range::kBipolar10V24), "");
  dev.fail = true;
  std::array<double, 3> mv{};
  EXPECT_FALSE(c.read(mv));  // the acquisition loop counts gyro_read_failures
}

TEST(Spidev, OpenErrorsAreOneLine) {
  SpidevTransport t;
  EXPECT_EQ(t.open("/dev/orientd-no-such-spidev", 1, 1000000), "cannot open /dev/orientd-no-such-spidev: No such file or directory");
  SpidevTransport u;
  EXPECT_EQ(u.open("/dev/null", 1, 1000000).rfind("/dev/null: cannot set SPI mode 1", 0), 0u);
}

}  // namespace
}  // namespace orientd::io
