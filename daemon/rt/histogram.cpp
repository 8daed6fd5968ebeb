#include "daemon/rt/histogram.hpp"

namespace orientd {

std::vector<std::pair<double, std::uint64_t>> LatencyHistogram::nonempty_bins() const {
  std::vector<std::pair<double, std::uint64_t>> out;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    const std::uint64_t n = bins_[i].load(std::memory_order_relaxed);
    if (n == 0) continue;
    // Bin 0: negative (edge 0); bin i: [i−1, i) bin widths; overflow: edge at the maximum.
    double edge = static_cast<double>(i) * static_cast<double>(bin_ns_) / 1000.0;
    if (i == 0) edge = 0.0;
    if (i == kBins + 1) edge = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1000.0;
    out.emplace_back(edge, n);
  }
  return out;
}

LatencySummary LatencyHistogram::summary() const {
  const auto bins = nonempty_bins();
  if (bins.empty()) return {};
  LatencySummary s = summarize_bins(bins, static_cast<double>(min_ns_.load(std::memory_order_relaxed)) / 1000.0,
                                    static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1000.0);
  s.overflow = bins_[kBins + 1].load(std::memory_order_relaxed);
  return s;
}

LatencySummary summarize_bins(const std::vector<std::pair<double, std::uint64_t>>& bins, double min_us, double max_us) {
  LatencySummary s;
  for (const auto& b : bins) s.count += b.second;
  if (s.count == 0) return s;
  s.min_us = min_us;
  s.max_us = max_us;
  auto quantile = [&](double q) {
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(s.count) + 0.999999);
    std::uint64_t acc = 0;
    for (const auto& b : bins) {
      acc += b.second;
      if (acc >= target) return b.first < max_us ? b.first : max_us;
    }
    return max_us;
  };
  s.median_us = quantile(0.5);
  s.p99_us = quantile(0.99);
  s.p999_us = quantile(0.999);
  return s;
}

}  // namespace orientd
