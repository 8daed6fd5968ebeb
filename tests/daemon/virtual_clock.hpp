// A clock for the cycle tests: time moves only when a test or the cycle makes it move. Each
// read advances it by `per_read` (standing in for compute time between the cycle's clock reads),
// a sleep jumps to its deadline plus `oversleep` (a late wake-up). No sleeps, no wall clock.
#pragma once

#include "daemon/rt/cycle_clock.hpp"

namespace orientd::test {

class VirtualClock final : public CycleClock {
 public:
  explicit VirtualClock(Timestamp start) : now_(start) {}
  Timestamp now() override {
    const Timestamp t = now_;
    now_ = now_ + per_read;
    return t;
  }
  void sleep_until(Timestamp t) override {
    if (t > now_) now_ = t;
    now_ = now_ + oversleep;
  }
  Timestamp sleep_then_spin_until(Timestamp t, Duration) override {
    if (t > now_) now_ = t;  // the spin ends on time: only the sleep before it can be late
    return now_;
  }
  void set(Timestamp t) { now_ = t; }
  void advance(Duration d) { now_ = now_ + d; }
  Timestamp peek() const { return now_; }

  Duration per_read{};
  Duration oversleep{};

 private:
  Timestamp now_;
};

}  // namespace orientd::test
