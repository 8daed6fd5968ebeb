// With the built-in simulator the truth of the run is known: each output with a source is
// compared with the truth row at its time tag (the rows sit on the output grid), per axis, for
// the status line (since the last line), the end of the run (all of it) and each phase of the
// simulated motion (PhaseTable).
#pragma once

#include "daemon/runtime/run_types.hpp"
#include "daemon/services/phase_table.hpp"
#include "daemon/sources/sim_sources.hpp"

namespace orientd {

class LiveError {
 public:
  struct Sums {
    Vec3 att_sq = Vec3::Zero();
    double rate_sq = 0;
    std::uint64_t n = 0;
  };

  // `output_rate_hz` places the truth rows; `run` bounds the phase table.
  void set_world(const SimWorld* world, Timestamp t0, double output_rate_hz, Duration run);
  void add(const EstimatorOutput& o);
  const Sums& since_reset() const { return interval_; }
  const Sums& total() const { return total_; }
  void reset_interval() { interval_ = {}; }
  // RMS and the phase table into the run's result.
  void fill(RunResult& r) const;

 private:
  const SimWorld* world_ = nullptr;
  std::int64_t period_ns_ = 100000000;
  Sums interval_{}, total_{};
  PhaseTable phases_;
};

}  // namespace orientd
