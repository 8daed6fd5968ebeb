// The systemd service protocol (Type=notify): READY=1 once every thread runs and the first output
// is sent, STATUS= a one-line summary, WATCHDOG=1 only while every real-time thread is healthy,
// STOPPING=1 at shutdown. Without NOTIFY_SOCKET (not under systemd) every call does nothing.
#pragma once

#include <string>

#include "pipeline/time.hpp"

namespace orientd {

class SystemdNotifier {
 public:
  SystemdNotifier();
  void ready();
  void status(const std::string& line);
  // Sends WATCHDOG=1 when healthy and half the watchdog interval has passed since the last kick.
  void watchdog(Timestamp now, bool healthy);
  void stopping();
  // While start-up makes progress (the simulator's world): EXTEND_TIMEOUT_USEC, so a slow machine
  // is not killed by TimeoutStartSec as long as this keeps coming; `within` is the time allowed
  // until the next call.
  void starting(Duration within, const std::string& status_line);
  bool watchdog_enabled() const { return watchdog_interval_.ns() > 0; }

 private:
  bool ready_sent_ = false;
  Duration watchdog_interval_;
  Timestamp last_kick_;
};

}  // namespace orientd
