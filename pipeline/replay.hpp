// Replay on a virtual clock: the estimator fed exactly as live, from recorded samples.
//
// Output instants t_j = j·period + phase (0 ≤ phase < period). Before each t_j every gyro sample with t ≤ t_j − cutoff and
// every tracker row with t_arrival ≤ t_j − cutoff is fed, merged in time order (gyro first on
// ties); then the output at t_j is taken. `cutoff` is the live runtime's compute lead plus input
// guard (run.compute_lead_s + run.input_guard_s): the live output thread feeds by this same rule,
// so a replay of its recording gives its outputs byte for byte. Outputs run from the first t_j at
// or after the first gyro sample to the first t_j that feeds the last gyro sample (the last t_j
// whose previous cycle's cutoff instant is before it): the live run's last cycle.
// Nothing else (no wall clock) enters, so the same inputs always give the same outputs.
#pragma once

#include <span>

#include "pipeline/estimator.hpp"

namespace orientd {

template <class OnOutput>
void replay(Estimator& est, std::span<const GyroSample> gyro, std::span<const TrackerSample> trackers, Duration period,
            OnOutput&& on_output, Duration cutoff = Duration{}, Duration phase = Duration{}) {
  if (gyro.empty() || period.ns() <= 0) return;
  const Timestamp first = gyro.front().t;
  const Timestamp last = gyro.back().t;
  std::int64_t j = (first - phase).ns() / period.ns();
  while (Timestamp::from_ns(j * period.ns()) + phase < first) ++j;
  while (Timestamp::from_ns((j - 1) * period.ns()) + phase >= first) --j;
  std::size_t gi = 0, ti = 0;
  for (Timestamp tj = Timestamp::from_ns(j * period.ns()) + phase; tj - period - cutoff < last; tj += period) {
    const Timestamp feed_until = tj - cutoff;
    while (true) {
      const bool g = gi < gyro.size() && gyro[gi].t <= feed_until;
      const bool t = ti < trackers.size() && trackers[ti].t_arrival <= feed_until;
      if (!g && !t) break;
      if (g && (!t || gyro[gi].t <= trackers[ti].t_arrival)) est.on_gyro(gyro[gi++]);
      else est.on_tracker(trackers[ti++]);
    }
    on_output(est.output_at(tj));
  }
}

}  // namespace orientd
