// Latency histograms: percentiles of known data, negative and overflow bins, and the
// cyclictest histogram parser on cyclictest's own output format.
#include <gtest/gtest.h>

#include "daemon/rt/histogram.hpp"
#include "daemon/cli/latency_command.hpp"

using namespace orientd;

TEST(LatencyHistogram, PercentilesOfAUniformRamp) {
  LatencyHistogram h;
  for (int us = 0; us < 1000; ++us) h.record(Duration::from_ns(us * 1000 + 500));  // 0.5 .. 999.5 µs
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.min_us, 0.5);
  EXPECT_DOUBLE_EQ(s.max_us, 999.5);
  EXPECT_NEAR(s.median_us, 500.0, 1.0);
  EXPECT_NEAR(s.p99_us, 990.0, 1.0);
  EXPECT_NEAR(s.p999_us, 999.5, 1.0);
}

TEST(LatencyHistogram, EarlyAndOverflowingSamples) {
  LatencyHistogram h;
  h.record(Duration::from_us(-3));
  for (int i = 0; i < 998; ++i) h.record(Duration::from_us(10));
  h.record(Duration::from_ms(50));  // beyond the 20 ms of 1 µs bins
  const LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.min_us, -3.0);
  EXPECT_DOUBLE_EQ(s.max_us, 50000.0);
  EXPECT_EQ(s.overflow, 1u);
  EXPECT_NEAR(s.median_us, 11.0, 0.01);
  EXPECT_DOUBLE_EQ(s.p999_us, 11.0);
}

TEST(LatencyHistogram, WiderBins) {
  LatencyHistogram h(10000);  // 10 µs bins
  for (int i = 0; i < 100; ++i) h.record(Duration::from_us(55));
  h.record(Duration::from_us(95));
  EXPECT_NEAR(h.summary().median_us, 60.0, 1e-9);  // the upper edge of [50, 60)
  EXPECT_NEAR(h.summary().max_us, 95.0, 1e-9);
}

TEST(Cyclictest, ParsesItsHistogramOutput) {
  const std::string text =
      "# /dev/cpu_dma_latency set to 0us\n# Histogram\n000000 000000\n000001 000000\n000002 000005\n000003 000090\n"
      "000004 000004\n000005 000000\n# Total: 000000100\n# Min Latencies: 00002\n# Avg Latencies: 00003\n"
      "# Max Latencies: 00250\n# Histogram Overflows: 00001\n# Histogram Overflow at cycle number:\n# Thread 0: 00037\n";
  LatencySummary s;
  std::vector<std::pair<double, std::uint64_t>> bins;
  ASSERT_TRUE(parse_cyclictest_histogram(text, s, bins));
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.min_us, 2.0);
  EXPECT_DOUBLE_EQ(s.max_us, 250.0);
  EXPECT_DOUBLE_EQ(s.median_us, 4.0);  // bin 3 holds [3, 4) µs
  EXPECT_DOUBLE_EQ(s.p99_us, 5.0);
  EXPECT_DOUBLE_EQ(s.p999_us, 250.0);
  EXPECT_EQ(s.overflow, 1u);
  LatencySummary none;
  EXPECT_FALSE(parse_cyclictest_histogram("garbage\n", none, bins = {}));
}

// The late wake-ups beside the output thread are counted from the same bins: bin "us" holds
// [us, us+1), so a threshold on a bin's lower edge counts it, and the overflow bin is counted.
TEST(Cyclictest, CountsTheWakeUpsAtLeastThisLate) {
  const std::string text =
      "# Histogram\n000002 000005\n000003 000090\n000004 000004\n# Min Latencies: 00002\n"
      "# Max Latencies: 25000\n# Histogram Overflows: 00001\n";
  LatencySummary s;
  std::vector<std::pair<double, std::uint64_t>> bins;
  ASSERT_TRUE(parse_cyclictest_histogram(text, s, bins));
  EXPECT_EQ(count_at_least(bins, 0.0), 100u);
  EXPECT_EQ(count_at_least(bins, 3.0), 95u);
  EXPECT_EQ(count_at_least(bins, 4.0), 5u);
  EXPECT_EQ(count_at_least(bins, 5.0), 1u);  // the overflow, 25 ms
  EXPECT_EQ(count_at_least(bins, 30000.0), 0u);
}
