#include "daemon/rt/clock.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {

const Timestamp kNow = Timestamp::from_ns(5'000'000'000);
constexpr std::int64_t kRealtimeMinusMono = 1'700'000'000'000'000'000;  // realtime ≈ 2023, monotonic 5 s

TEST(KernelReceiveTime, ConvertsRealtimeToTheMonotonicTimeline) {
  const std::int64_t rx = kNow.ns() - 3'000'000 + kRealtimeMinusMono;  // received 3 ms before now
  EXPECT_EQ(kernel_receive_time(rx, kRealtimeMinusMono, kNow, Duration::from_s(1)).ns(), kNow.ns() - 3'000'000);
}

TEST(KernelReceiveTime, FallsBackToNowWithoutATimeOrAfterAClockStep) {
  EXPECT_EQ(kernel_receive_time(0, kRealtimeMinusMono, kNow, Duration::from_s(1)), kNow);  // no kernel time
  // Realtime stepped back by 10 s since the frame: the frame looks 10 s in the future.
  EXPECT_EQ(kernel_receive_time(kNow.ns() + 10'000'000'000 + kRealtimeMinusMono, kRealtimeMinusMono, kNow, Duration::from_s(1)),
            kNow);
  // Stepped forward: the frame looks older than any read delay.
  EXPECT_EQ(kernel_receive_time(kNow.ns() - 2'000'000'000 + kRealtimeMinusMono, kRealtimeMinusMono, kNow, Duration::from_s(1)),
            kNow);
}

TEST(KernelReceiveTime, TheClockOffsetMatchesBothClocks) {
  const std::int64_t d = realtime_minus_monotonic_ns();
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  const std::int64_t rt_ns = static_cast<std::int64_t>(rt.tv_sec) * 1'000'000'000 + rt.tv_nsec;
  const Timestamp mono = monotonic_now();
  EXPECT_NEAR(static_cast<double>(rt_ns - d - mono.ns()), 0.0, 50e6);  // same instant within 50 ms
}

}  // namespace
