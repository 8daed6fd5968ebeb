#include "daemon/services/sd_notify.hpp"

#include <systemd/sd-daemon.h>

namespace orientd {

SystemdNotifier::SystemdNotifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_interval_ = Duration::from_us(static_cast<std::int64_t>(usec));
}

void SystemdNotifier::ready() {
  if (ready_sent_) return;
  ready_sent_ = true;
  sd_notify(0, "READY=1");
}

void SystemdNotifier::status(const std::string& line) { sd_notify(0, ("STATUS=" + line).c_str()); }

void SystemdNotifier::watchdog(Timestamp now, bool healthy) {
  if (!watchdog_enabled() || !healthy || now - last_kick_ < watchdog_interval_ / 2) return;
  last_kick_ = now;
  sd_notify(0, "WATCHDOG=1");
}

void SystemdNotifier::stopping() { sd_notify(0, "STOPPING=1"); }

void SystemdNotifier::starting(Duration within, const std::string& status_line) {
  if (ready_sent_) return;
  const std::string msg = "EXTEND_TIMEOUT_USEC=" + std::to_string(within.ns() / 1000) + "\nSTATUS=" + status_line;
  sd_notify(0, msg.c_str());
}

}  // namespace orientd
