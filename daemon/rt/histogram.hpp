// A latency histogram written by one real-time thread and read by any other while it runs.
//
// kBins bins of bin_ns each (1 µs by default: 0..20 ms), one bin for negative values (early) and one overflow bin,
// plus the exact minimum and maximum. Recording is a few relaxed atomic stores: no allocation,
// lock or system call. Readers see a consistent-enough picture for reports (each bin is exact;
// bins read at slightly different moments). Percentiles are the upper edge of the bin reached.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <vector>

#include "pipeline/time.hpp"

namespace orientd {

struct LatencySummary {
  std::uint64_t count = 0;
  double min_us = 0, median_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  std::uint64_t overflow = 0;  // samples beyond the last bin (reported with the exact max)
};

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 20000;

  explicit LatencyHistogram(std::int64_t bin_ns = 1000) : bin_ns_(bin_ns) {}

  // Single writer.
  void record(Duration d) noexcept {
    const std::int64_t ns = d.ns();
    std::size_t bin;
    if (ns < 0) bin = 0;
    else if (ns >= static_cast<std::int64_t>(kBins) * bin_ns_) bin = kBins + 1;
    else bin = 1 + static_cast<std::size_t>(ns / bin_ns_);
    bins_[bin].store(bins_[bin].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (ns < min_ns_.load(std::memory_order_relaxed)) min_ns_.store(ns, std::memory_order_relaxed);
    if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }

  // Any thread. Allocates (not for real-time threads).
  LatencySummary summary() const;
  // (upper edge µs, count) for every non-empty bin, for reports and plots.
  std::vector<std::pair<double, std::uint64_t>> nonempty_bins() const;

 private:
  std::int64_t bin_ns_;
  std::array<std::atomic<std::uint64_t>, kBins + 2> bins_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> min_ns_{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> max_ns_{std::numeric_limits<std::int64_t>::min()};
};

// The same statistics from a plain bin list (e.g. cyclictest's histogram: count per µs).
LatencySummary summarize_bins(const std::vector<std::pair<double, std::uint64_t>>& upper_edge_us_count, double min_us,
                              double max_us);

}  // namespace orientd
