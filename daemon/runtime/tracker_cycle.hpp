// The tracker thread's cycle: wait until a tracker link is readable or the source's next result
// is due (at most 100 ms, so the heartbeat runs at 10 Hz or more), then take every result there
// is and push it to the output thread. The wait needs real descriptors; the taking is step(),
// which the cycle tests (tests/daemon/tracker_cycle_test.cpp) drive on a virtual clock.
#pragma once

#include <atomic>

#include "daemon/rt/cycle_clock.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/sources/sources.hpp"

namespace orientd {

struct TrackerCycleLinks {
  TrackerSource& source;
  TrackerRing& results;           // → output thread
  TrackerLinkState& link_state;   // → supervisor (status, housekeeping frames)
  RuntimeCounters& counters;
  ThreadHealth& health;
};

class TrackerCycle {
 public:
  static constexpr Duration kMaxWait = Duration::from_ms(100);

  explicit TrackerCycle(const TrackerCycleLinks& links) : l_(links) {}

  // How long the wait at `now` may last: until the source's next due result, at most kMaxWait.
  Duration wait_limit(Timestamp now) const noexcept;
  // Blocks in ppoll on `stop_fd` and the source's descriptors for at most wait_limit().
  void wait(int stop_fd, CycleClock& clock) const noexcept;
  // Takes every result available now and pushes it (a full ring drops the newest, counted).
  void step(CycleClock& clock) noexcept;
  // The thread's body: wait and take, until `stop` (stop_fd wakes the wait).
  void run(int stop_fd, const std::atomic<bool>& stop, CycleClock& clock) noexcept;

 private:
  TrackerCycleLinks l_;
};

}  // namespace orientd
