// What the supervisor keeps of a run and reports: the outputs drained into files
// (recorder.hpp), the live error against the simulated truth (live_error.hpp), health
// (health_monitor.hpp), the saved calibration (calibration_saver.hpp), the status line, the
// answer to `orientd status` (status_report.hpp), the inputs of the 1 Hz CAN housekeeping set,
// and systemd's READY, WATCHDOG, STATUS and STOPPING. On the supervisor thread: it may
// allocate, block on I/O and log.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/rt/runtime_shared.hpp"
#include "daemon/runtime/calibration_saver.hpp"
#include "daemon/runtime/health_monitor.hpp"
#include "daemon/runtime/live_error.hpp"
#include "daemon/runtime/recorder.hpp"
#include "daemon/runtime/run_types.hpp"
#include "daemon/services/sd_notify.hpp"

namespace orientd {

class CanInputs;
struct HousekeepingInputs;

class RunMonitor {
 public:
  RunMonitor(const RuntimeOptions& opt, RuntimeShared& shared);

  // Opens output.csv and the recording.
  Status open_files(const EstimatorConfig& estimator_cfg);
  // The simulated truth (null: none) and where the run starts.
  void set_world(const SimWorld* world, Timestamp t0);
  // The CAN inputs' time-sync state joins the status answer (nullptr: no CAN inputs).
  void set_can_inputs(const CanInputs* inputs) { inputs_ = inputs; }

  void drain();
  Health health(Timestamp now) const { return health_.at(now); }
  // While the run is in progress: remembers any unhealthy moment, feeds systemd's watchdog.
  void check_health(Timestamp now);
  void maybe_status(Timestamp now);
  void maybe_persist(Timestamp now) { saver_.maybe_save(now); }
  // The answer to `orientd status` (human text, or JSON).
  std::string render_status(bool json, Timestamp now) const;
  // Everything the 1 Hz CAN housekeeping set reports, at `now`.
  HousekeepingInputs housekeeping_inputs(Timestamp now) const;
  // Final save, status line and summary (healthy = never found unhealthy); closes the files.
  void finish(RunResult& r);

 private:
  void on_output(const OutputWire& w);
  std::string status_line(Timestamp now, bool final_line) const;

  const RuntimeOptions& opt_;
  RuntimeShared& shared_;
  Recorder recorder_;
  LiveError live_error_;
  HealthMonitor health_;
  CalibrationSaver saver_;
  SystemdNotifier systemd_;
  const SimWorld* world_ = nullptr;
  const CanInputs* inputs_ = nullptr;
  Timestamp t0_, next_status_;
  std::uint64_t misses_at_last_status_ = 0;  // deadline_misses at the last status line
  OutputWire last_{};
  std::uint64_t outputs_seen_ = 0;
  std::uint64_t unhealthy_checks_ = 0;
  int late_reports_ = 0;
};

}  // namespace orientd
