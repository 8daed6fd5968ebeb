// The non-real-time side of the live daemon: drains the rings into files and stdout, compares
// outputs with the simulated truth, prints status lines and judges health. It runs on the
// thread that called Runtime::run() and may allocate, block on I/O and log.
#pragma once

#include <array>
#include <cstdio>
#include <string>

#include "daemon/phase_table.hpp"
#include "daemon/rings.hpp"
#include "daemon/runtime.hpp"
#include "daemon/sd_notify.hpp"
#include "daemon/sim_sources.hpp"

namespace orientd {

class CanInputs;
struct HousekeepingInputs;

class Housekeeping {
 public:
  Housekeeping(const RuntimeOptions& opt, const RuntimeCounters& counters, const RuntimeHistograms& hist,
               const SnapshotSlot& snapshot, OutputRing& outputs, FrameRing& frames, RecordGyroRing& rec_gyro,
               RecordTrackerRing& rec_trackers, const ThreadHealth& acq, const ThreadHealth& trk, const ThreadHealth& out);
  ~Housekeeping();
  Housekeeping(const Housekeeping&) = delete;
  Housekeeping& operator=(const Housekeeping&) = delete;

  // Opens the output and recording files; the recording gets the effective config, with the
  // estimator section the estimator really ran with. Returns an error line, or "".
  std::string open_files(const EstimatorConfig& estimator_cfg);
  // The simulated truth (on the monotonic timeline) for live errors; written to the recording.
  void set_world(const SimWorld* world, Timestamp t0);
  // The CAN inputs' time-sync state joins the status answer (nullptr: no CAN inputs).
  void set_can_inputs(const CanInputs* inputs) { inputs_ = inputs; }
  // What the tracker thread last heard (status, housekeeping frames) and the time-sync slot.
  void set_links(const TrackerLinkState* trackers, const TimeSyncSlot* sync) { trackers_ = trackers, sync_ = sync; }
  // Everything the 1 Hz CAN housekeeping set reports, at `now`.
  HousekeepingInputs housekeeping_inputs(Timestamp now) const;
  void drain();
  void maybe_status(Timestamp now);
  // The answer to `orientd status` (human text, or JSON).
  std::string render_status(bool json, Timestamp now) const;
  // Saves the calibration at persist.interval_s (persist.enabled); finish() saves once more.
  void maybe_persist(Timestamp now);
  // Every real-time thread runs, its heartbeat is younger than run.heartbeat_timeout_s, and the
  // trigger delivers edges. The first fault found decides the kind; `reason` names it for status
  // (nullptr when healthy).
  struct Health {
    enum class Fault { kNone, kThreadStopped, kThreadSilent, kTriggerLost };
    Fault fault = Fault::kNone;
    const char* reason = nullptr;
  };
  Health health(Timestamp now) const;
  bool healthy(Timestamp now) const { return health(now).fault == Health::Fault::kNone; }
  const char* unhealthy_reason(Timestamp now) const { return health(now).reason; }
  // Called while the run is in progress: remembers any unhealthy moment.
  void check_health(Timestamp now);
  // Final status line and summary (healthy = never found unhealthy); closes the files.
  void finish(RunResult& r);

 private:
  struct ErrorSums {
    Vec3 att_sq = Vec3::Zero();
    double rate_sq = 0;
    std::uint64_t n = 0;
  };
  void on_output(const OutputWire& w);
  void persist_now();
  std::string status_line(Timestamp now, bool final_line) const;
  std::string tracker_links_text(Timestamp now, std::uint8_t mode) const;

  const RuntimeOptions& opt_;
  const RuntimeCounters& counters_;
  const RuntimeHistograms& hist_;
  const SnapshotSlot& snapshot_;
  OutputRing& outputs_;
  FrameRing& frames_;
  RecordGyroRing& rec_gyro_;
  RecordTrackerRing& rec_trackers_;
  const ThreadHealth& acq_;
  const ThreadHealth& trk_;
  const ThreadHealth& out_;

  const SimWorld* world_ = nullptr;
  Timestamp t0_;
  Timestamp next_status_;
  std::FILE* output_csv_ = nullptr;
  std::FILE* rec_output_ = nullptr;
  std::FILE* rec_gyro_csv_ = nullptr;
  std::FILE* rec_trackers_csv_ = nullptr;
  std::array<std::int64_t, 256> sent_by_counter_{};
  ErrorSums interval_{}, total_{};
  PhaseTable phases_;
  std::uint64_t misses_at_last_status_ = 0;  // deadline_misses at the last status line
  OutputWire last_{};
  std::uint64_t outputs_seen_ = 0;
  bool write_error_ = false;
  std::uint64_t unhealthy_checks_ = 0;
  const CanInputs* inputs_ = nullptr;
  const TrackerLinkState* trackers_ = nullptr;
  const TimeSyncSlot* sync_ = nullptr;
  bool last_persist_failed_ = false;
  int late_reports_ = 0;
  std::uint32_t ground_ = 0;
  Timestamp next_persist_;
  std::uint64_t persist_saves_ = 0, persist_failures_ = 0;
  SystemdNotifier systemd_;
};

}  // namespace orientd
