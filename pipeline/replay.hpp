// Replay on a virtual clock: the estimator fed exactly as live, from recorded samples.
//
// Output instants t_j = j·period. Before each t_j every gyro sample with t ≤ t_j and every
// tracker row with t_arrival ≤ t_j is fed, merged in time order (gyro first on ties); then the
// output at t_j is taken. Nothing else (no wall clock) enters, so the same inputs always give the
// same outputs.
#pragma once

#include <span>

#include "pipeline/estimator.hpp"

namespace orientd {

template <class OnOutput>
void replay(Estimator& est, std::span<const GyroSample> gyro, std::span<const TrackerSample> trackers, Duration period,
            OnOutput&& on_output) {
  if (gyro.empty() || period.ns() <= 0) return;
  const Timestamp first = gyro.front().t;
  const Timestamp last = gyro.back().t;
  std::int64_t j = first.ns() / period.ns();
  if (Timestamp::from_ns(j * period.ns()) < first) ++j;
  std::size_t gi = 0, ti = 0;
  for (Timestamp tj = Timestamp::from_ns(j * period.ns()); tj <= last; tj += period) {
    while (true) {
      const bool g = gi < gyro.size() && gyro[gi].t <= tj;
      const bool t = ti < trackers.size() && trackers[ti].t_arrival <= tj;
      if (!g && !t) break;
      if (g && (!t || gyro[gi].t <= trackers[ti].t_arrival)) est.on_gyro(gyro[gi++]);
      else est.on_tracker(trackers[ti++]);
    }
    on_output(est.output_at(tj));
  }
}

}  // namespace orientd
