// The clock a real-time thread's cycle reads and sleeps on. Live it is CLOCK_MONOTONIC
// (clock.hpp); the cycle tests drive the same cycle code on a virtual clock, one step at a time,
// with no sleeps and no wall clock (tests/daemon/virtual_clock.hpp). A virtual call costs a few
// ns against cycles of 1.4 ms (acquisition) and 100 ms (output).
#pragma once

#include "daemon/rt/clock.hpp"

namespace orientd {

class CycleClock {
 public:
  virtual ~CycleClock() = default;
  virtual Timestamp now() = 0;
  // Returns at or after `t` (absolute: a late wake-up never shifts later deadlines).
  virtual void sleep_until(Timestamp t) = 0;
  // Sleeps until `t` − `spin`, then busy-waits until `t`; returns the time it stopped waiting.
  virtual Timestamp sleep_then_spin_until(Timestamp t, Duration spin) = 0;
};

class MonotonicClock final : public CycleClock {
 public:
  Timestamp now() override { return monotonic_now(); }
  void sleep_until(Timestamp t) override { orientd::sleep_until(t); }
  Timestamp sleep_then_spin_until(Timestamp t, Duration spin) override { return orientd::sleep_then_spin_until(t, spin); }
};

}  // namespace orientd
