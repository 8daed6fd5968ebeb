#include "daemon/runtime/supervisor.hpp"

#include <poll.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "daemon/runtime/config_reload.hpp"
#include "daemon/runtime/run_signals.hpp"

namespace orientd {

bool Supervisor::on_signal(std::string& reason) {
  signalfd_siginfo si{};
  if (read(sig_fd_, &si, sizeof si) != static_cast<ssize_t>(sizeof si)) return true;
  if (si.ssi_signo == SIGHUP) {
    (void)reload_config(opt_.config_path, opt_.config_overrides, opt_.config);  // it reports on stderr
    return true;
  }
  reason = signal_name(static_cast<int>(si.ssi_signo));
  return false;
}

std::string Supervisor::run() {
  const OrientdConfig& cfg = opt_.config;
  const bool can_out = cfg.io.output == OutputSinkKind::kCan;
  pollfd pfds[3] = {{sig_fd_, POLLIN, 0}, {svc_.status.fd(), POLLIN, 0}, {-1, POLLIN, 0}};
  std::string reason;
  while (true) {
    pfds[2].fd = svc_.inputs ? svc_.can_inputs.fd() : -1;  // it changes when the inputs' socket is re-opened
    poll(pfds, 3, 20);                                     // a negative fd is skipped
    // POLLERR too: a failed interface reports its error once, and a socket left unread would
    // make every poll return at once.
    if (pfds[2].revents & (POLLIN | POLLERR)) svc_.can_inputs.drain(monotonic_now());
    // Every pass, not only when readable: clients past their time are dropped here.
    svc_.status.serve(monotonic_now(), [&](bool json) { return hk_.render_status(json, monotonic_now()); });
    shared_.counters.status_clients_dropped.store(svc_.status.dropped(), std::memory_order_relaxed);
    if ((pfds[0].revents & POLLIN) && !on_signal(reason)) return reason;
    hk_.drain();
    if (shared_.output_done.load(std::memory_order_acquire)) return "duration";
    const Timestamp t = monotonic_now();
    const auto& scripted = opt_.scripted_commands;
    for (; next_scripted_ < scripted.size() && t >= t_first_ + scripted[next_scripted_].first; ++next_scripted_)
      if (!shared_.control_ring->try_push(scripted[next_scripted_].second)) bump(shared_.counters.control_ring_drops);
    // Health once the first cycles had time to run (heartbeats start with the loops).
    if (t > t_first_ + cfg.run.heartbeat_timeout) hk_.check_health(t);
    hk_.maybe_status(t);
    hk_.maybe_persist(t);
    if (svc_.housekeeping_frames && svc_.can_housekeeping.due(t)) svc_.can_housekeeping.send(hk_.housekeeping_inputs(t));
    if (svc_.inputs) svc_.can_inputs.maintain(t);
    if (svc_.housekeeping_frames) svc_.can_housekeeping.maintain(t);
    if (can_out) maintain_output_socket(t);
  }
}

void Supervisor::maintain_output_socket(Timestamp now) {
  CanSocketHandoff& h = shared_.can_handoff;
  if (const int old = h.retired.exchange(-1, std::memory_order_acq_rel); old >= 0) close(old);
  const std::uint64_t errors = shared_.counters.can_write_errors.load(std::memory_order_relaxed);
  if (errors != out_errors_seen_) out_errors_seen_ = errors, out_reopen_.failed(now);
  else out_reopen_.maybe_settled(now);
  if (h.fresh.load(std::memory_order_acquire) >= 0 || h.retired.load(std::memory_order_acquire) >= 0) return;
  io::CanSocket s;
  const OrientdConfig& cfg = opt_.config;
  if (reopen_if_due(out_reopen_, now, "CAN output", shared_.counters.can_reopens, shared_.counters.can_reopen_failures,
                    [&] { return s.open(cfg.can.interface, cfg.can.fd); }))
    h.fresh.store(s.release(), std::memory_order_release);
}

void Supervisor::finish() {
  for (std::atomic<int>* left : {&shared_.can_handoff.fresh, &shared_.can_handoff.retired})
    if (const int fd = left->exchange(-1); fd >= 0) close(fd);
}

}  // namespace orientd
