// `orientd latency`: the full live pipeline as in production, with its latency histograms
// reported (min / median / p99 / p99.9 / max), a JSON report, a histogram PNG and, optionally,
// cyclictest run beside it for comparison: at the acquisition thread's CPU, priority and rate
// (--cyclictest), and at the output thread's (--cyclictest-output), so a late wake-up or a late
// send can be told apart from what this machine does to any thread of that priority.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "daemon/cli/run_command.hpp"

namespace orientd {

struct LatencyOptions {
  RunOptions run{};
  std::string report_json = "latency.json";
  std::string plot_png = "latency.png";
  bool cyclictest = false;         // beside the acquisition thread
  bool cyclictest_output = false;  // beside the output thread
};

int run_latency_command(LatencyOptions o);

// cyclictest's histogram output (-h N) parsed into the same summary; false if nothing parsed.
bool parse_cyclictest_histogram(const std::string& text, LatencySummary& out,
                                std::vector<std::pair<double, std::uint64_t>>& bins);

// Of cyclictest's parsed bins (upper edge, count; 1 µs wide, the overflow bin at the max), the
// wake-ups at least `threshold_us` late.
std::uint64_t count_at_least(const std::vector<std::pair<double, std::uint64_t>>& bins, double threshold_us);

}  // namespace orientd
