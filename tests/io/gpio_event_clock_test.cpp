// Kernels before 5.7 stamp GPIO line events on CLOCK_REALTIME; the daemon refuses them at start.
#include "io/gpio_edge_line.hpp"

#include <gtest/gtest.h>

using orientd::io::gpio_events_on_monotonic;

TEST(GpioEventClock, KernelReleases) {
  EXPECT_FALSE(gpio_events_on_monotonic("4.19.0-27-amd64"));
  EXPECT_FALSE(gpio_events_on_monotonic("5.4.0-150-generic"));
  EXPECT_FALSE(gpio_events_on_monotonic("5.6.19"));
  EXPECT_TRUE(gpio_events_on_monotonic("5.7.0"));
  EXPECT_TRUE(gpio_events_on_monotonic("5.10.0-35-arm64"));
  EXPECT_TRUE(gpio_events_on_monotonic("6.1.0-28-amd64"));
  EXPECT_TRUE(gpio_events_on_monotonic("10.0"));
  // Unparsable: assumed new; the stamps are then checked as they arrive.
  EXPECT_TRUE(gpio_events_on_monotonic(""));
  EXPECT_TRUE(gpio_events_on_monotonic("custom"));
  EXPECT_TRUE(gpio_events_on_monotonic("5"));
}
