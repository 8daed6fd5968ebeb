// The ADC sample's time stamp against the device model's own record of when it converted
// (tests/io/fake_ads8688.hpp): the acquisition thread wakes late after the trigger edge, the
// driver takes its time before and after the three frames, and the stamp must still be the
// middle channel's conversion instant to within the model's stated error, not the edge's time.
#include "daemon/sources/adc_gyro_source.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/io/fake_ads8688.hpp"

using namespace orientd;
using io::FakeAds8688;

namespace {
Timestamp model_clock() { return Timestamp::from_ns(FakeAds8688::now_ns); }
}  // namespace

TEST(AdcTiming, StampIsTheMiddleChannelsConversionNotTheEdge) {
  FakeAds8688 dev;
  io::Ads8688 adc(dev);
  ASSERT_TRUE(adc.init(io::Ads8688Range::kUnipolar5V12).ok());
  struct Case {
    std::uint32_t speed_hz;
    std::int64_t wake_late_ns, setup_ns, gap_ns, return_ns;
  } cases[] = {
      {10000000, 42000, 8000, 0, 8000},      // a median wake-up, symmetric driver latencies
      {10000000, 2800000, 25000, 0, 4000},   // the worst wake-up measured, slow set-up
      {17000000, 111000, 3000, 1000, 12000}, // the fastest SCLK, a chip-select gap, slow return
  };
  for (const auto& c : cases) {
    dev.speed_hz = c.speed_hz, dev.setup_ns = c.setup_ns, dev.gap_ns = c.gap_ns, dev.return_ns = c.return_ns;
    for (auto& v : dev.converted_at_ns) v.clear();
    AdcGyroSource src(adc, c.speed_hz, &model_clock);
    const Timestamp edge = model_clock();
    FakeAds8688::now_ns += c.wake_late_ns;  // the thread runs this late after the edge
    GyroSample s;
    ASSERT_TRUE(src.read(edge, s));
    ASSERT_EQ(dev.converted_at_ns[1].size(), 1u);
    const std::int64_t truth = dev.converted_at_ns[1].front();
    // The model's error bound: half the set-up/return asymmetry plus the chip-select gaps.
    const std::int64_t bound = std::llabs(c.setup_ns - c.return_ns) / 2 + c.gap_ns + 1;
    EXPECT_LE(std::llabs(s.t.ns() - truth), bound) << "wake " << c.wake_late_ns << " ns";
    // Not the edge's time (as stamped before): the stamp is after the whole wake-up.
    EXPECT_GT(s.t.ns() - edge.ns(), c.wake_late_ns);
    // Channels 0 and 2 one frame either side.
    EXPECT_EQ(truth - dev.converted_at_ns[0].back(), io::ads8688::frame_ns(c.speed_hz) + c.gap_ns);
    FakeAds8688::now_ns += 1000000;
  }
}
