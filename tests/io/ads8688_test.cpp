// The ADS8688 driver against a model of the device behind a fake SPI transport: 32-bit frames,
// command in the first half, the conversion of the previously selected channel (or a register's
// value) in the second; reset, range registers, manual channel selection. Checks the frames the
// driver sends, the channel order of the pipelined reads, the code-to-mV conversion of every
// range, and the failures a real board shows (no device, wrong mode, transfer errors).
#include "io/ads8688.hpp"
#include "tests/io/fake_ads8688.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace orientd::io {
namespace {

TEST(Ads8688, InitResetsSetsAndVerifiesRanges) {
  FakeAds8688 dev;
  Ads8688 adc(dev);
  ASSERT_TRUE(adc.init(Ads8688Range::kUnipolar5V12).ok());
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
  ASSERT_TRUE(adc.init(Ads8688Range::kUnipolar5V12).ok());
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
  const std::string e = a.init(Ads8688Range::kUnipolar5V12).message();
  EXPECT_NE(e.find("reads back 0xFF instead of 0x06"), std::string::npos) << e;
  FakeAds8688 broken;
  broken.fail = true;
  Ads8688 b(broken);
  EXPECT_EQ(b.init(Ads8688Range::kBipolar10V24).message(), "ADS8688: SPI transfer failed (reset)");
  FakeAds8688 dev;
  Ads8688 c(dev);
  ASSERT_TRUE(c.init(Ads8688Range::kBipolar10V24).ok());
  dev.fail = true;
  std::array<double, 3> mv{};
  EXPECT_FALSE(c.read(mv));  // the acquisition loop counts gyro_read_failures
}

TEST(Spidev, OpenErrorsAreOneLine) {
  SpidevTransport t;
  EXPECT_EQ(t.open("/dev/orientd-no-such-spidev", 1, 1000000).message(), "cannot open /dev/orientd-no-such-spidev: No such file or directory");
  SpidevTransport u;
  EXPECT_EQ(u.open("/dev/null", 1, 1000000).message().rfind("/dev/null: cannot set SPI mode 1", 0), 0u);
}

}  // namespace
}  // namespace orientd::io
