#include "daemon/runtime/health_monitor.hpp"

namespace orientd {

Health HealthMonitor::at(Timestamp now) const {
  using Fault = Health::Fault;
  static constexpr const char* kStopped[] = {"acquisition thread stopped", "tracker thread stopped", "output thread stopped"};
  static constexpr const char* kSilent[] = {"acquisition thread silent", "tracker thread silent", "output thread silent"};
  for (int i = 0; i < 3; ++i) {
    const ThreadHealth& h = *threads_[i];
    if (!h.running.load(std::memory_order_relaxed)) return {Fault::kThreadStopped, kStopped[i]};
    if (now.ns() - h.heartbeat_ns.load(std::memory_order_relaxed) > timeout_.ns()) return {Fault::kThreadSilent, kSilent[i]};
  }
  if (threads_[0]->fault.load(std::memory_order_relaxed)) return {Fault::kTriggerLost, "trigger lost"};
  return {};
}

}  // namespace orientd
