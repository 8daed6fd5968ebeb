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

// The replay loop over pull sources; `last_gyro_t` is the stamp of the last gyro sample (the end
// of the data). The gyro source must yield samples in increasing stamp order for the end rule to
// hold; the estimator itself rejects and counts any that do not.
template <class GyroSrc, class TrackerSrc, class OnOutput>
void replay_sources(Estimator& est, GyroSrc& gyro, TrackerSrc& trackers, Timestamp first_gyro_t, Timestamp last_gyro_t,
                    const FeedRule& rule, OnOutput&& on_output) {
  if (rule.period.ns() <= 0 || last_gyro_t < first_gyro_t) return;
  std::optional<GyroSample> g;
  std::optional<TrackerSample> t;
  GyroSample gs;
  TrackerSample ts;
  if (gyro.next(gs)) g = gs;
  if (trackers.next(ts)) t = ts;
  for (std::int64_t j = rule.first_index_at_or_after(first_gyro_t);; ++j) {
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
    if (rule.covers_end(tj, last_gyro_t)) break;
  }
}

template <class OnOutput>
void replay(Estimator& est, std::span<const GyroSample> gyro, std::span<const TrackerSample> trackers,
            const FeedRule& rule, OnOutput&& on_output) {
  if (gyro.empty()) return;
  SpanSource<GyroSample> g(gyro);
  SpanSource<TrackerSample> t(trackers);
  replay_sources(est, g, t, gyro.front().t, gyro.back().t, rule, on_output);
}

}  // namespace orientd
