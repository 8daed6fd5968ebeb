// Health of the run: every real-time thread runs, its heartbeat is younger than
// run.heartbeat_timeout_s, and the trigger delivers edges. The first fault found decides.
#pragma once

#include "config/orientd_config.hpp"
#include "daemon/rt/runtime_counters.hpp"

namespace orientd {

struct Health {
  enum class Fault { kNone, kThreadStopped, kThreadSilent, kTriggerLost };
  Fault fault = Fault::kNone;
  const char* reason = nullptr;  // names the fault for status (nullptr when healthy)
  bool ok() const { return fault == Fault::kNone; }
};

class HealthMonitor {
 public:
  // `timeout` is read at each check: SIGHUP may change it.
  HealthMonitor(const ThreadHealth& acq, const ThreadHealth& trk, const ThreadHealth& out, const Duration& timeout)
      : threads_{&acq, &trk, &out}, timeout_(timeout) {}
  Health at(Timestamp now) const;

 private:
  const ThreadHealth* threads_[3];
  const Duration& timeout_;
};

}  // namespace orientd
