// The feed rule: which inputs the output at t_j may use. One definition, called by the live
// output thread (daemon/runtime/runtime.cpp), `orientd replay`, the simulator's in-memory runs, the
// benchmarks and every accuracy test, so what is measured is what the daemon does.
//
// Output instants are t_j = j·period + phase. The output at t_j uses every gyro sample stamped
// t ≤ t_j − cutoff and every tracker row that arrived at t_arrival ≤ t_j − cutoff, merged in
// stamp order (gyro first on ties). `cutoff` is the live runtime's compute lead plus its input
// guard (run.compute_lead_s + run.input_guard_s): the output thread wakes compute_lead before
// t_j, and an input stamped within input_guard of that wake-up may still be on its way into the
// ring. An input that reaches the output thread after the cycle whose cutoff covers it was fed
// is late: it is fed to the next cycle and counted (`late_inputs`); replay cannot see lateness,
// which is why live equals replay only while late_inputs stays 0.
#pragma once

#include <cstdint>

#include "pipeline/time.hpp"

namespace orientd {

struct FeedRule {
  Duration period = Duration::from_ms(100);
  Duration phase{};   // 0 ≤ phase < period
  Duration cutoff{};  // compute_lead + input_guard

  Timestamp instant(std::int64_t j) const { return Timestamp::from_ns(j * period.ns()) + phase; }
  // Index of the first output instant at or after t.
  std::int64_t first_index_at_or_after(Timestamp t) const {
    const std::int64_t p = period.ns();
    const std::int64_t x = (t - phase).ns();
    return x >= 0 ? (x + p - 1) / p : -((-x) / p);
  }
  // The newest stamp the output at t_j may use.
  Timestamp feed_until(Timestamp t_j) const { return t_j - cutoff; }
  bool may_use(Timestamp stamp, Timestamp t_j) const { return stamp <= feed_until(t_j); }
  // Arrived after the previous cycle's feed yet stamped within its cutoff.
  bool late_for(Timestamp stamp, Timestamp t_j) const { return stamp <= feed_until(t_j - period); }
  // Merge order of a gyro sample and a tracker row that are both due: gyro first on ties.
  static bool gyro_first(Timestamp gyro_t, Timestamp tracker_arrival) { return gyro_t <= tracker_arrival; }
};

}  // namespace orientd
