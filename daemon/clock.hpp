// The daemon's timeline: CLOCK_MONOTONIC as a Timestamp, and absolute-deadline sleeps on it.
#pragma once

#include <cerrno>
#include <ctime>

#include "pipeline/time.hpp"

namespace orientd {

inline Timestamp monotonic_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Timestamp::from_ns(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec);
}

inline timespec to_timespec(Timestamp t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.ns() / 1000000000);
  ts.tv_nsec = static_cast<long>(t.ns() % 1000000000);
  return ts;
}

// Sleeps until `t` (absolute, so a late wake-up never shifts later deadlines). Signals are
// blocked in every thread (they arrive through signalfd), so EINTR only comes from a debugger.
inline void sleep_until(Timestamp t) {
  const timespec ts = to_timespec(t);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Sleeps until `t` − spin, then busy-waits on the clock until `t`: the send instant no longer
// carries the scheduler's wake-up latency, as long as that latency is below `spin`. Bounded:
// at most `spin` (plus one clock read) of busy CPU per call.
inline Timestamp sleep_then_spin_until(Timestamp t, Duration spin) {
  if (spin.ns() > 0) sleep_until(t - spin);
  Timestamp now = monotonic_now();
  while (now < t) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
    now = monotonic_now();
  }
  return now;
}

}  // namespace orientd
