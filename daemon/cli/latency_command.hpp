// `orientd latency`: the full live pipeline as in production, with its latency histograms
// reported (min / median / p99 / p99.9 / max), a JSON report, a histogram PNG and, optionally,
// cyclictest run beside it at the acquisition thread's CPU and priority for comparison.
#pragma once

#include <string>

#include "daemon/cli/run_command.hpp"

namespace orientd {

struct LatencyOptions {
  RunOptions run{};
  std::string report_json = "latency.json";
  std::string plot_png = "latency.png";
  bool cyclictest = false;
};

int run_latency_command(LatencyOptions o);

// cyclictest's histogram output (-h N) parsed into the same summary; false if nothing parsed.
bool parse_cyclictest_histogram(const std::string& text, LatencySummary& out,
                                std::vector<std::pair<double, std::uint64_t>>& bins);

}  // namespace orientd
