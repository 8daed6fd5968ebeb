// Re-opening the CAN sockets when their interface fails: a USB adapter unplugged and plugged
// back, a driver reset, `ip link delete`/`add`. A socket bound to an interface that went away
// stays bound to its dead index and fails every write (ENXIO, ENODEV) or reads nothing; a new
// socket on the same name binds to the new one. Attempts back off from 0.1 s to 10 s, doubling
// while the failures go on, and start again at 0.1 s once the sockets work for a second.
// (A controller that went bus-off is restarted by the kernel, `restart-ms`, not by a new socket:
// docs/systemd.md says how to set it.)
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>

#include "daemon/rt/runtime_counters.hpp"
#include "pipeline/status.hpp"
#include "pipeline/time.hpp"

namespace orientd {

class ReopenBackoff {
 public:
  static constexpr Duration kFirst = Duration::from_ms(100);
  static constexpr Duration kMax = Duration::from_s(10);

  // The socket failed at `now`: an attempt is scheduled, unless one already is.
  void failed(Timestamp now) {
    if (!pending_) next_ = now + delay_, pending_ = true;
    last_failure_ = now;
  }
  bool due(Timestamp now) const { return pending_ && now >= next_; }
  // An attempt was made (whatever came of it): the next one, if failures go on, waits twice as long.
  void attempted() {
    pending_ = false;
    delay_ = Duration::from_ns(std::min(2 * delay_.ns(), kMax.ns()));
  }
  // No failure for a second: the next failure is retried quickly again.
  void maybe_settled(Timestamp now) {
    if (!pending_ && now - last_failure_ > Duration::from_s(1)) delay_ = kFirst;
  }
  Duration delay() const { return delay_; }
  bool pending() const { return pending_; }

 private:
  Duration delay_ = kFirst;
  Timestamp next_, last_failure_;
  bool pending_ = false;
};

// One re-open attempt by `open()` (which returns a Status), if the back-off says one
// is due: counted as a re-open or a failure and said on stderr (`what` names the socket). The
// three CAN sockets (inputs, housekeeping set, output) re-open through this. True when re-opened.
template <class Open>
bool reopen_if_due(ReopenBackoff& backoff, Timestamp now, const char* what, std::atomic<std::uint64_t>& reopens,
                   std::atomic<std::uint64_t>& failures, Open&& open) {
  if (!backoff.due(now)) return false;
  backoff.attempted();
  if (const Status s = open(); !s) {
    bump(failures);
    backoff.failed(now);
    std::fprintf(stderr, "orientd: %s: re-open failed: %s (next try in %.1f s)\n", what, s.message().c_str(), backoff.delay().to_seconds());
    return false;
  }
  bump(reopens);
  std::fprintf(stderr, "orientd: %s: socket re-opened after a failure\n", what);
  return true;
}

}  // namespace orientd
