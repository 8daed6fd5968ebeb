// The output thread's cycle: at t_j − compute_lead it applies the flight computer's commands,
// feeds the estimator every input the feed rule allows for t_j, computes the estimate for t_j,
// waits until t_j and sends the set. One cycle is one call of step(), with the clock passed in,
// so the live thread (runtime.cpp) and the cycle tests (tests/daemon/output_cycle_test.cpp, on
// a virtual clock) run the same code.
#pragma once

#include <atomic>
#include <cstdint>

#include "config/orientd_config.hpp"
#include "daemon/rt/cycle_clock.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_histograms.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/sources/sources.hpp"
#include "pipeline/estimator.hpp"
#include "pipeline/feed_rule.hpp"

namespace orientd {

// Fixed for the run.
struct OutputCycleSettings {
  FeedRule rule;
  Duration compute_lead;   // run.compute_lead_s: wake-up before t_j
  Duration send_deadline;  // run.send_deadline_s: a send later than t_j + this is a deadline miss
  Duration send_spin;      // run.send_spin_s: busy-wait before t_j
  io::OutputCodecConfig codec;
  CalibrationState ground_calibration{};  // what "reset calibration" goes back to
  Quat ground_lambda = quat_identity();   // "set Λ" is relative to this

  // From the config; the ground values are the estimator's before any saved calibration.
  static OutputCycleSettings from(const OrientdConfig& cfg, const CalibrationState& ground_calibration,
                                  const Quat& ground_lambda);
};

// What the cycle reads and writes; each is owned by the runtime and outlives the cycle.
struct OutputCycleLinks {
  GyroRing& gyro;              // ← acquisition
  TrackerRing& trackers;       // ← trackers
  ControlRing& commands;       // ← supervisor (accepted flight-computer commands)
  OutputRing& outputs;         // → supervisor (output.csv, live error)
  RecordGyroRing* record_gyro;          // → supervisor, the inputs used; null: not recording
  RecordTrackerRing* record_trackers;   // null: not recording
  OutputSink& sink;
  const TimeSyncSlot& time_sync;        // ← supervisor: the flight computer's clock
  SnapshotSlot& snapshot;               // → supervisor (status)
  RuntimeCounters& counters;
  RuntimeHistograms& hist;
  ThreadHealth& health;
};

class OutputCycle {
 public:
  OutputCycle(const OutputCycleSettings& s, Estimator& est, const OutputCycleLinks& links) : s_(s), est_(est), l_(links) {}

  Timestamp instant(std::int64_t j) const { return s_.rule.instant(j); }
  Timestamp wake_time(std::int64_t j) const { return instant(j) - s_.compute_lead; }

  // Output j, called once the clock has reached wake_time(j) (a late call is measured as wake-up
  // latency). Never allocates, locks or blocks except in the clock's wait for t_j.
  void step(std::int64_t j, CycleClock& clock) noexcept;
  // The thread's body: outputs first_j, first_j + 1, … up to last_tj, until `stop`.
  void run(std::int64_t first_j, Timestamp last_tj, const std::atomic<bool>& stop, CycleClock& clock) noexcept;

  io::TrackerMode tracker_mode() const { return mode_; }
  std::uint64_t cycles() const { return cycles_; }

 private:
  void apply_commands() noexcept;
  void feed(Timestamp t_j, CycleClock& clock) noexcept;
  void publish_snapshot(const OutputWire& last) noexcept;

  OutputCycleSettings s_;
  Estimator& est_;
  OutputCycleLinks l_;
  io::TrackerMode mode_ = io::TrackerMode::kBoth;  // command 0x04
  std::uint8_t counter_ = 0;                       // the sets' rolling counter
  std::uint64_t cycles_ = 0;
};

}  // namespace orientd
