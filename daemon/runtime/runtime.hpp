// The live daemon: three real-time threads and a supervisor thread joined by lock-free rings.
//
//   acquisition (700 Hz, woken by the trigger) ──gyro ring──────┐
//   tracker reader (both trackers)            ──tracker ring───┤
//                                                               ▼
//   output (10 Hz, absolute deadlines): at t_j − compute_lead it feeds the estimator every input
//     stamped up to t_j − compute_lead − input_guard (the replay rule), computes the estimate for
//     t_j, sleeps until t_j and sends; the time tag is t_j, the send time is measured.
//        ├─output ring──► supervisor: output.csv, live error against the simulated truth
//        ├─frame ring───► supervisor: frames as can-utils text on stdout (stdout sink)
//        ├─record rings─► supervisor: the inputs the estimator used (gyro.csv, trackers.csv)
//        └─snapshot (seqlock)─► supervisor: counters, calibration, Λ for status
//   supervisor (SCHED_OTHER, the calling thread): signals (signalfd), status lines, files,
//     health, the end of the run.
// Real-time threads never allocate, lock, log or block after start-up; each loss is counted
// where it happens (runtime_counters.hpp) and reported by the supervisor.
#pragma once

#include <memory>

#include "daemon/runtime/run_signals.hpp"
#include "daemon/runtime/run_types.hpp"
#include "daemon/rt/runtime_histograms.hpp"

namespace orientd {

class Runtime {
 public:
  explicit Runtime(RuntimeOptions o);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // Runs until the configured duration ends or SIGTERM/SIGINT arrives; returns the outcome.
  RunResult run();
  const RuntimeHistograms& histograms() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orientd
