// Replay on a virtual clock: the estimator fed exactly as live, from recorded samples, by the
// feed rule (pipeline/feed_rule.hpp).
//
// Outputs run from the first t_j at or after the first gyro sample to the first t_j whose feed
// covers the last gyro sample (the live run's last cycle); no output is written past the data.
// Nothing else (no wall clock) enters, so the same inputs always give the same outputs.
//
// Inputs come from pull sources, so a file can be streamed without holding it in memory:
//   bool next(Sample&)   — the next sample in stamp order, false at the end.
// Spans of samples are wrapped by SpanSource.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "pipeline/estimator.hpp"
#include "pipeline/feed_rule.hpp"

namespace orientd {

template <class T>
class SpanSource {
 public:
  explicit SpanSource(std::span<const T> s) : s_(s) {}
  bool next(T& out) {
    if (i_ >= s_.size()) return false;
    out = s_[i_++];
    return true;
  }

 private:
  std::span<const T> s_;
  std::size_t i_ = 0;
};

struct ReplayResult {
  std::uint64_t outputs = 0;
  std::uint64_t trackers_after_end = 0;  // tracker rows arrived after the last output's feed: not used
};

// The replay loop over pull sources. The last output is the first whose feed took the last gyro
// sample (the source ran dry); a source that stops on an error ends the run there too (the caller
// reports the error).
template <class GyroSrc, class TrackerSrc, class OnOutput>
ReplayResult replay_sources(Estimator& est, GyroSrc& gyro, TrackerSrc& trackers, const FeedRule& rule,
                            OnOutput&& on_output) {
  ReplayResult result;
  std::optional<GyroSample> g;
  std::optional<TrackerSample> t;
  GyroSample gs;
  TrackerSample ts;
  if (gyro.next(gs)) g = gs;
  if (trackers.next(ts)) t = ts;
  if (!g || rule.period.ns() <= 0) return result;
  for (std::int64_t j = rule.first_index_at_or_after(g->t);; ++j) {
    const Timestamp tj = rule.instant(j);
    while (true) {
      const bool g_ok = g && rule.may_use(g->t, tj);
      const bool t_ok = t && rule.may_use(t->t_arrival, tj);
      if (!g_ok && !t_ok) break;
      if (g_ok && (!t_ok || FeedRule::gyro_first(g->t, t->t_arrival))) {
        est.on_gyro(*g);
        if (gyro.next(gs)) g = gs; else g.reset();
      } else {
        est.on_tracker(*t);
        if (trackers.next(ts)) t = ts; else t.reset();
      }
    }
    on_output(est.output_at(tj));
    ++result.outputs;
    if (!g) break;
  }
  for (; t; t = trackers.next(ts) ? std::optional<TrackerSample>(ts) : std::nullopt) ++result.trackers_after_end;
  return result;
}

template <class OnOutput>
void replay(Estimator& est, std::span<const GyroSample> gyro, std::span<const TrackerSample> trackers,
            const FeedRule& rule, OnOutput&& on_output) {
  SpanSource<GyroSample> g(gyro);
  SpanSource<TrackerSample> t(trackers);
  replay_sources(est, g, t, rule, on_output);
}

}  // namespace orientd
