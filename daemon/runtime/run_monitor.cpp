#include "daemon/runtime/run_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "daemon/rt/clock.hpp"
#include "daemon/runtime/status_report.hpp"
#include "daemon/services/can_housekeeping.hpp"
#include "daemon/services/can_inputs.hpp"
#include "io/csv.hpp"
#include "pipeline/estimator.hpp"

namespace orientd {

RunMonitor::RunMonitor(const RuntimeOptions& opt, RuntimeShared& shared)
    : opt_(opt),
      shared_(shared),
      recorder_(opt, *shared.frame_ring, *shared.record_gyro, *shared.record_trackers),
      health_(shared.acq_health, shared.trk_health, shared.out_health, opt.config.run.heartbeat_timeout),
      saver_(opt.config, shared.snapshot) {}

Status RunMonitor::open_files(const EstimatorConfig& estimator_cfg) {
  saver_.set_ground(estimator_cfg);
  return recorder_.open(estimator_cfg);
}

void RunMonitor::set_world(const SimWorld* world, Timestamp t0) {
  world_ = world;
  t0_ = t0;
  next_status_ = t0 + opt_.config.run.status_interval;
  saver_.start(t0);
  live_error_.set_world(world, t0, opt_.config.output.rate_hz, opt_.config.run.duration);
  if (world_) recorder_.write_truth(*world_, t0);
}

void RunMonitor::on_output(const OutputWire& w) {
  if (++outputs_seen_ == 1) systemd_.ready();  // every thread runs and the first output is out
  last_ = w;
  const EstimatorOutput o = from_wire(w);
  recorder_.on_output(w, o);
  // A late frame set is reported with what made it late (throttled: the first 20, then counted).
  if (Duration::from_ns(w.sent_ns) - Duration::from_ns(w.t_ns) > opt_.config.run.send_deadline && late_reports_++ < 20)
    std::fprintf(stderr, "orientd: warning: output for t=%s sent %.3f ms late (wake-up %.3f ms late, compute %.3f ms)%s\n",
                 io::format_seconds(o.t).c_str(), static_cast<double>(w.sent_ns - w.t_ns) * 1e-6,
                 static_cast<double>(w.wake_late_ns) * 1e-6, static_cast<double>(w.compute_ns) * 1e-6,
                 late_reports_ == 20 ? "; further late outputs are only counted" : "");
  live_error_.add(o);
}

void RunMonitor::drain() {
  OutputWire w;
  while (shared_.output_ring->try_pop(w)) on_output(w);
  recorder_.drain();
}

void RunMonitor::check_health(Timestamp now) {
  const bool ok = health(now).ok();
  if (!ok) ++unhealthy_checks_;
  systemd_.watchdog(now, ok);  // WATCHDOG=1 only while every real-time thread checks in
}

HousekeepingInputs RunMonitor::housekeeping_inputs(Timestamp now) const {
  HousekeepingInputs in;
  in.counters = shared_.counters.load();
  in.snapshot = shared_.snapshot.load();
  in.now = now;
  in.uptime = now - t0_;
  switch (health(now).fault) {
    case Health::Fault::kNone: in.health |= io::kHealthOk; break;
    case Health::Fault::kTriggerLost: in.health |= io::kHealthTriggerLost; break;
    case Health::Fault::kThreadStopped:
    case Health::Fault::kThreadSilent: in.health |= io::kHealthThreadSilent; break;
  }
  if (shared_.time_sync.synced.load(std::memory_order_acquire)) in.health |= io::kHealthTimeSynced;
  if (inputs_ && inputs_->bus_state() >= io::CanBusState::kErrorPassive) in.health |= io::kHealthCanErrorPassive;
  if (inputs_ && inputs_->bus_state() == io::CanBusState::kBusOff) in.health |= io::kHealthCanBusOff;
  if (saver_.failing()) in.health |= io::kHealthPersistFailing;
  for (int i = 0; i < 2; ++i) {
    in.tracker_last_arrival_ns[i] = shared_.tracker_link_state.last_arrival_ns[i].load(std::memory_order_relaxed);
    in.tracker_last_valid[i] = shared_.tracker_link_state.last_valid[i].load(std::memory_order_relaxed);
  }
  return in;
}

std::string RunMonitor::status_line(Timestamp now, bool final_line) const {
  const RuntimeCounterValues c = shared_.counters.load();
  const LatencySummary send = shared_.hist.send_minus_tj.summary();
  const LiveError::Sums& e = final_line ? live_error_.total() : live_error_.since_reset();
  char err[96] = "err -";
  if (e.n > 0) {
    const Vec3 rms = (e.att_sq / static_cast<double>(e.n)).cwiseSqrt();
    std::snprintf(err, sizeof err, "err att %.1f %.1f %.1f\" rate %.1f\"/s", rms.x(), rms.y(), rms.z(),
                  std::sqrt(e.rate_sq / static_cast<double>(e.n)));
  }
  const std::uint64_t losses = c.gyro_ring_drops + c.tracker_ring_drops + c.output_ring_drops + c.frame_ring_drops +
                               c.record_drops + c.missed_edges + c.gyro_read_failures + c.can_queue_full + c.can_write_errors;
  const Health h = health(now);
  auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  // The joint kind's window M; a kind without one is named instead ("predict kalman").
  char source[32];
  const char* src_name = to_string(static_cast<OutputSource>(last_.source));
  if (estimator_has_window(opt_.config.estimator)) std::snprintf(source, sizeof source, "%s M=%d", src_name, last_.window);
  else std::snprintf(source, sizeof source, "%s %s", src_name, opt_.config.estimator.kind.c_str());
  char b[512];
  std::snprintf(b, sizeof b,
                "# orientd %s%6.1f s | %s | %s | gyro %llu trk %llu out %llu | late %llu lost %llu miss %llu/%llu "
                "overrun %llu | send-tj p99.9 %.0f max %.0f us | %s",
                final_line ? "final " : "", (now - t0_).to_seconds(), source, err, u(c.gyro_edges), u(c.tracker_samples), u(c.output_cycles), u(c.late_inputs), u(losses),
                u(c.deadline_misses), u(c.missed_ticks), u(c.compute_overruns), send.p999_us, send.max_us,
                final_line ? "" : (h.ok() ? "healthy" : "UNHEALTHY: "));
  std::string line = b;
  if (final_line) return line;
  if (h.reason) return line + h.reason;
  // Healthy for the watchdog, but output sets went out late since the last line: say so, so a
  // late set is never reported as plain "healthy".
  if (const std::uint64_t late = c.deadline_misses - misses_at_last_status_; late > 0) {
    std::snprintf(b, sizeof b, ", but %llu set%s sent > %.0f us after t_j since the last line", u(late), late == 1 ? "" : "s",
                  opt_.config.run.send_deadline.to_seconds() * 1e6);
    line += b;
  }
  return line;
}

void RunMonitor::maybe_status(Timestamp now) {
  if (now < next_status_) return;
  while (next_status_ <= now) next_status_ += opt_.config.run.status_interval;
  const std::string line = status_line(now, false);
  if (opt_.print_status) std::printf("%s\n", line.c_str());
  systemd_.status(line.substr(line.find("orientd") + 8));
  std::fflush(stdout);
  live_error_.reset_interval();
  misses_at_last_status_ = shared_.counters.load().deadline_misses;
}

std::string RunMonitor::render_status(bool json, Timestamp now) const {
  StatusReport r;
  r.snapshot = shared_.snapshot.load();
  r.counters = shared_.counters.load();
  // Before the first output cycle the threads have no heartbeat yet: "starting", not "silent".
  r.starting = r.snapshot.cycles == 0 && now < t0_ + opt_.config.run.heartbeat_timeout;
  const char* why = r.starting ? "starting" : health(now).reason;
  r.healthy = why == nullptr;
  r.reason = why ? why : "";
  r.uptime_s = std::max(0.0, (now - t0_).to_seconds());
  r.window_estimator = estimator_has_window(opt_.config.estimator);
  r.estimator_kind = opt_.config.estimator.kind;
  for (int i = 0; i < 3; ++i) {
    r.sigma_attitude_arcsec[i] = r.snapshot.last.sigma_attitude_rad[i] / kRadPerArcsec;
    r.sigma_rate_arcsec_s[i] = r.snapshot.last.sigma_rate_rad_s[i] / kRadPerArcsec;
  }
  const HousekeepingInputs links = housekeeping_inputs(now);
  for (int i = 0; i < 2; ++i) {
    const std::int64_t at = links.tracker_last_arrival_ns[i];
    r.trackers[i] = {at != 0, at ? (now - Timestamp::from_ns(at)).to_seconds() : -1.0, links.tracker_last_valid[i]};
  }
  if (world_) r.simulated = true, r.sim_epoch_ns = world_->t0.ns(), r.sim_run_ns = opt_.config.run.duration.ns();
  r.send_minus_tj = shared_.hist.send_minus_tj.summary();
  r.trigger_wake = shared_.hist.trigger_wake.summary();
  r.output_wake = shared_.hist.output_wake.summary();
  if (inputs_) r.time_sync = inputs_->status(json, now);
  return json ? status_json(r) : status_text(r);
}

void RunMonitor::finish(RunResult& r) {
  systemd_.stopping();
  if (opt_.config.persist.enabled) {
    saver_.save_now();
    std::printf("# calibration saved %llu times to %s (%llu failures)\n", static_cast<unsigned long long>(saver_.saves()),
                opt_.config.persist.path.c_str(), static_cast<unsigned long long>(saver_.failures()));
  }
  live_error_.fill(r);
  if (!recorder_.close()) std::fprintf(stderr, "orientd: a write error occurred on an output or recording file\n");
  r.healthy = unhealthy_checks_ == 0;
  std::printf("%s (stopped by %s; %s)\n", status_line(monotonic_now(), true).c_str(), r.stop_reason.c_str(),
              r.healthy ? "healthy throughout" : "UNHEALTHY at some point");
}

}  // namespace orientd
