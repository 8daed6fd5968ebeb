#include "daemon/runtime/acquisition_cycle.hpp"

namespace orientd {

bool AcquisitionCycle::step(CycleClock& clock) noexcept {
  RuntimeCounters& counters = l_.counters;
  Timestamp edge;
  const auto r = l_.trigger.wait(edge);
  if (r == TriggerSource::Result::kStop) return false;
  const Timestamp woke = clock.now();
  if (r == TriggerSource::Result::kTimeout || r == TriggerSource::Result::kError) {
    // Trigger lost: a fault until the next edge; the thread itself stays alive.
    l_.health.fault.store(true, std::memory_order_relaxed);
    if (r == TriggerSource::Result::kTimeout) {
      bump(counters.trigger_timeouts);
    } else {
      bump(counters.trigger_errors);
      clock.sleep_until(woke + kErrorBackoff);
    }
    heartbeat(l_.health, clock.now(), Duration{});
    have_last_ = false;
    return true;
  }
  l_.health.fault.store(false, std::memory_order_relaxed);
  l_.hist.trigger_wake.record(woke - edge);
  bump(counters.gyro_edges);
  if (have_last_ && edge - last_edge_ > period_ * 3 / 2) {
    bump(counters.trigger_gaps);
    const std::int64_t lost = ((edge - last_edge_).ns() + period_.ns() / 2) / period_.ns() - 1;
    bump(counters.missed_edges, static_cast<std::uint64_t>(lost > 0 ? lost : 0));
  }
  last_edge_ = edge;
  have_last_ = true;
  GyroSample s;
  if (!l_.gyro.read(edge, s)) {
    bump(counters.gyro_read_failures);
  } else if (!l_.samples.try_push(GyroEntry{s, clock.now()})) {
    bump(counters.gyro_ring_drops);  // policy: drop the newest sample, count it
  }
  const Timestamp done = clock.now();
  l_.hist.acquisition_exec.record(done - woke);
  heartbeat(l_.health, done, done - woke);
  return true;
}

void AcquisitionCycle::run(CycleClock& clock) noexcept {
  l_.health.running.store(true, std::memory_order_relaxed);
  while (step(clock)) {
  }
  l_.health.running.store(false, std::memory_order_relaxed);
}

}  // namespace orientd
