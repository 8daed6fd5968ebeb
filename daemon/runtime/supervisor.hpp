// The supervisor: the thread that called Runtime::run, at normal priority, once the real-time
// threads run. Each pass (every 20 ms, or sooner when a descriptor is ready) it reads the
// signals (stop, SIGHUP reload), the CAN inputs and the status socket, drains the rings into
// files, hands scripted commands to the output thread, judges health, prints status, saves the
// calibration, sends the CAN housekeeping set and re-opens failed CAN sockets. It may allocate,
// block on I/O and log; the real-time threads never wait for it.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/services/can_reopen.hpp"
#include "daemon/runtime/run_monitor.hpp"
#include "daemon/runtime/run_types.hpp"
#include "daemon/rt/runtime_shared.hpp"
#include "daemon/runtime/wiring.hpp"

namespace orientd {

class Supervisor {
 public:
  Supervisor(RuntimeOptions& opt, RuntimeShared& shared, RunMonitor& hk, Services& services, int sig_fd, Timestamp t_first)
      : opt_(opt), shared_(shared), hk_(hk), svc_(services), sig_fd_(sig_fd), t_first_(t_first) {}

  // Until the run's last output or a stop signal; returns the stop reason ("duration", "SIGTERM", …).
  std::string run();
  // After the real-time threads are joined: closes what the output thread left in the hand-over.
  void finish();

 private:
  // io.output = "can": write errors from the output thread are a failed socket (a queue full is
  // not); a new one is opened with back-off and handed over (daemon/services/can_reopen.hpp), and the one
  // it replaced is closed here, off the real-time thread.
  void maintain_output_socket(Timestamp now);
  // A signal read: false when it stops the run (`reason` set).
  bool on_signal(std::string& reason);

  RuntimeOptions& opt_;
  RuntimeShared& shared_;
  RunMonitor& hk_;
  Services& svc_;
  int sig_fd_;
  Timestamp t_first_;
  std::size_t next_scripted_ = 0;
  ReopenBackoff out_reopen_;
  std::uint64_t out_errors_seen_ = 0;
};

}  // namespace orientd
