// What a live run is given (RuntimeOptions) and what it gives back (RunResult): shared by the
// runtime, the supervisor and the commands that start a run.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "config/orientd_config.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/rt/wire.hpp"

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

}  // namespace orientd
