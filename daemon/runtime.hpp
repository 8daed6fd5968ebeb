// The live daemon: three real-time threads and a housekeeping thread joined by lock-free rings.
//
//   acquisition (700 Hz, woken by the trigger) ──gyro ring──────┐
//   tracker reader (both trackers)            ──tracker ring───┤
//                                                               ▼
//   output (10 Hz, absolute deadlines): at t_j − compute_lead it feeds the estimator every input
//     stamped up to t_j − compute_lead − input_guard (the replay rule), computes the estimate for
//     t_j, sleeps until t_j and sends; the time tag is t_j, the send time is measured.
//        ├─output ring──► housekeeping: output.csv, live error against the simulated truth
//        ├─frame ring───► housekeeping: frames as can-utils text on stdout (stdout sink)
//        ├─record rings─► housekeeping: the inputs the estimator used (gyro.csv, trackers.csv)
//        └─snapshot (seqlock)─► housekeeping: counters, calibration, Λ for status
//   housekeeping (SCHED_OTHER, the calling thread): signals (signalfd), status lines, files,
//     health, the end of the run.
// Real-time threads never allocate, lock, log or block after start-up; each loss is counted
// where it happens (runtime_counters.hpp) and reported by housekeeping.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "config/orientd_config.hpp"
#include "daemon/histogram.hpp"
#include "daemon/rings.hpp"
#include "daemon/runtime_counters.hpp"
#include "daemon/wire.hpp"

namespace orientd {

struct RuntimeOptions {
  OrientdConfig config{};
  std::string config_path;        // re-read on SIGHUP ("" = the built-in default)
  std::vector<std::string> config_overrides;  // --set KEY=VALUE, applied again on SIGHUP
  bool require_rt = false;        // missing real-time privileges refuse start-up
  std::string record_dir;         // record inputs, truth, config and output here ("" = no)
  std::string output_csv;         // write the outputs here too ("" = no)
  bool print_frames = true;       // stdout sink: one can-utils text line per frame
  bool print_status = true;       // a status line every run.status_interval_s
  // Test hook: each real-time thread calls it once, right before its loop (after set-up).
  std::function<void()> on_rt_loop_start;
  // Test hook: commands handed to the output thread at these times after the first output, as
  // accepted flight-computer commands are (through the command ring).
  std::vector<std::pair<Duration, ControlCommand>> scripted_commands;
};

// Latency histograms (µs), each written by one real-time thread.
struct RuntimeHistograms {
  LatencyHistogram trigger_wake{1000};   // acquisition: wake-up − edge time
  LatencyHistogram acquisition_exec{1000};  // acquisition: wake-up to sample pushed
  LatencyHistogram ring_transit{10000};  // gyro sample: pushed → taken by the output thread (10 µs bins)
  LatencyHistogram output_wake{1000};    // output: wake-up − (t_j − compute_lead)
  LatencyHistogram feed{1000};           // output: feeding the cycle's inputs (filters, calibration, fusion)
  LatencyHistogram predict{1000};        // output: the estimate for t_j (predictor / integration)
  LatencyHistogram cycle_compute{1000};  // output: feed + predict, the estimator's work per cycle (wake-up excluded)
  LatencyHistogram gyro_sample{100};     // output: one rate-sensor sample into the estimator (100 ns bins)
  LatencyHistogram encode{1000};         // output: CAN encoding
  LatencyHistogram send_minus_tj{1000};  // output: measured send time − t_j
};

struct RunResult {
  int exit_code = 0;
  std::string stop_reason;        // "duration", "SIGTERM", "SIGINT", "setup"
  bool started = false;           // false: stopped (or failed) before the threads ran
  RuntimeCounterValues counters{};
  // Longest loop body of each real-time thread (wake-up to going back to sleep), µs.
  double worst_cycle_us_acquisition = 0, worst_cycle_us_trackers = 0, worst_cycle_us_output = 0;
  EstimatorSnapshot estimator{};
  bool healthy = false;
  double run_s = 0;
  // Live error against the simulated truth over outputs with a source (arcsec, arcsec/s).
  Vec3 att_rms_arcsec = Vec3::Zero();
  double rate_rms_arcsec_s = 0;
  std::uint64_t truth_compared = 0;
  std::string phase_table;        // the same per phase of the simulated motion (PhaseTable), "# " lines
};

// Blocks SIGTERM, SIGINT and SIGHUP in the calling thread (and every thread it starts later);
// Runtime::run reads them from a signalfd. Call it first thing in a command that runs the daemon.
bool block_stop_signals();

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
