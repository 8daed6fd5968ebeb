// The daemon's timeline: CLOCK_MONOTONIC as a Timestamp, and absolute-deadline sleeps on it.
#pragma once

#include <algorithm>
#include <cerrno>
#include <ctime>

#include "pipeline/cpu_relax.hpp"
#include "pipeline/time.hpp"

namespace orientd {

inline Timestamp monotonic_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Timestamp::from_ns(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec);
}

// Kernel receive timestamps (SO_TIMESTAMPNS) are on CLOCK_REALTIME. `realtime_minus_monotonic`
// is read once per batch of frames; a frame's time on the daemon's timeline is its kernel time
// minus that. The receive time is taken as `now` instead when there is no kernel time (0), or
// when the converted time is after `now` or older than `max_age`: CLOCK_REALTIME was stepped
// (NTP, settimeofday) between the frame and the conversion.
inline std::int64_t realtime_minus_monotonic_ns() {
  timespec rt{}, mono{};
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &rt);
  return (static_cast<std::int64_t>(rt.tv_sec) - mono.tv_sec) * 1000000000 + (rt.tv_nsec - mono.tv_nsec);
}
inline Timestamp kernel_receive_time(std::int64_t rx_realtime_ns, std::int64_t realtime_minus_monotonic, Timestamp now,
                                     Duration max_age) {
  if (rx_realtime_ns == 0) return now;
  const Timestamp t = Timestamp::from_ns(rx_realtime_ns - realtime_minus_monotonic);
  return t > now || t < now - max_age ? now : t;
}

// A frame just read: its receive time, bounded by the moment it was read (frames keep arriving
// while a batch drains, so the batch's start is not a bound), and whether that is the kernel's.
struct ReceiveTime {
  Timestamp t;
  bool kernel = false;
};
inline ReceiveTime place_received(std::int64_t rx_realtime_ns, std::int64_t realtime_minus_monotonic, Timestamp batch_start) {
  const Timestamp read_at = std::max(batch_start, monotonic_now());
  const Timestamp t = kernel_receive_time(rx_realtime_ns, realtime_minus_monotonic, read_at, Duration::from_s(1));
  return {t, rx_realtime_ns != 0 && t != read_at};
}

// The one Timestamp/Duration → timespec conversion (an absolute deadline, a relative timeout;
// both non-negative here).
inline timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}
inline timespec to_timespec(Timestamp t) { return to_timespec(t.ns()); }
inline timespec to_timespec(Duration d) { return to_timespec(d.ns()); }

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
    cpu_relax();
    now = monotonic_now();
  }
  return now;
}

}  // namespace orientd
