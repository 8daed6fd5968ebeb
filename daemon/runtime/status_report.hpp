// The answer to `orientd status`: every field gathered once into a StatusReport, then printed as
// text for a person or as JSON for a program. The CAN inputs' time-sync part is rendered by the
// inputs themselves (services/can_inputs.hpp), in the format asked for.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/rt/runtime_counters.hpp"
#include "daemon/rt/wire.hpp"
#include "daemon/rt/histogram.hpp"

namespace orientd {

struct StatusReport {
  bool healthy = false;
  bool starting = false;      // before the first output cycle: not yet judged
  std::string reason;         // why not healthy ("starting" while starting), "" when healthy
  double uptime_s = 0;
  bool window_estimator = true;  // the kind has a window M (the joint kind), shown; else its name is
  std::string estimator_kind;    // estimator.kind
  EstimatorSnapshot snapshot{};  // counters, calibration, Λ, the newest output, cycles, mode
  RuntimeCounterValues counters{};
  double sigma_attitude_arcsec[3] = {0, 0, 0};  // the estimator's own 1σ of the newest output
  double sigma_rate_arcsec_s[3] = {0, 0, 0};
  struct Tracker {
    bool heard = false;
    double age_s = -1;  // since its last result (-1: never heard)
    bool valid = false; // the tracker's own flag on that result
  } trackers[2];
  bool simulated = false;  // the built-in simulator: its epoch and run length follow
  std::int64_t sim_epoch_ns = 0, sim_run_ns = 0;
  LatencySummary send_minus_tj{}, trigger_wake{}, output_wake{};
  std::string time_sync;   // the CAN inputs' part, already in the format asked for ("" = none)
};

std::string status_text(const StatusReport& r);
std::string status_json(const StatusReport& r);

}  // namespace orientd
