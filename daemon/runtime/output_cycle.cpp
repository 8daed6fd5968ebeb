#include "daemon/runtime/output_cycle.hpp"

namespace orientd {

OutputCycleSettings OutputCycleSettings::from(const OrientdConfig& cfg, const CalibrationState& ground_calibration,
                                              const Quat& ground_lambda) {
  OutputCycleSettings s;
  s.rule = feed_rule(cfg);
  s.compute_lead = cfg.run.compute_lead;
  s.send_deadline = cfg.run.send_deadline;
  s.send_spin = cfg.run.send_spin;
  s.codec.base_id = static_cast<std::uint32_t>(cfg.can.output_base_id);
  s.codec.fd = cfg.can.fd;
  s.ground_calibration = ground_calibration;
  s.ground_lambda = ground_lambda;
  return s;
}

// Flight-computer commands, between cycles: this thread owns the estimator.
void OutputCycle::apply_commands() noexcept {
  ControlCommand c;
  while (l_.commands.try_pop(c)) {
    bool ok = true;
    switch (c.kind) {
      case ControlCommand::kResetCalibration: ok = est_.import_calibration(s_.ground_calibration); break;
      case ControlCommand::kSetLambda:
        ok = est_.set_lambda(s_.ground_lambda * exp_rotvec(Vec3(c.rotvec_rad[0], c.rotvec_rad[1], c.rotvec_rad[2])));
        break;
      case ControlCommand::kSelectMode: mode_ = c.mode; break;
    }
    bump(ok ? l_.counters.commands_applied : l_.counters.commands_refused);
  }
}

// Feeds every input the output at t_j may use, by the feed rule (pipeline/feed_rule.hpp), so a
// recording replays to the same outputs; an input the previous cycle should have had is late.
void OutputCycle::feed(Timestamp t_j, CycleClock& clock) noexcept {
  const FeedRule& rule = s_.rule;
  while (true) {
    const GyroEntry* g = l_.gyro.front();
    const TrackerEntry* t = l_.trackers.front();
    const bool g_ok = g && rule.may_use(g->sample.t, t_j);
    const bool t_ok = t && rule.may_use(Timestamp::from_ns(t->sample.t_arrival_ns), t_j);
    if (!g_ok && !t_ok) break;
    if (g_ok && (!t_ok || FeedRule::gyro_first(g->sample.t, Timestamp::from_ns(t->sample.t_arrival_ns)))) {
      const GyroSample s = g->sample;
      // Timed when taken, not at the cycle's wake-up: a sample pushed while this cycle feeds
      // would otherwise show a negative transit.
      l_.hist.ring_transit.record(clock.now() - g->pushed);
      l_.gyro.pop();
      if (rule.late_for(s.t, t_j)) bump(l_.counters.late_inputs);
      const Timestamp before = clock.now();
      est_.on_gyro(s);
      l_.hist.gyro_sample.record(clock.now() - before);
      if (l_.record_gyro && !l_.record_gyro->try_push(s)) bump(l_.counters.record_drops);  // policy: drop newest, count
    } else {
      const TrackerWire w = t->sample;
      l_.trackers.pop();
      if (rule.late_for(Timestamp::from_ns(w.t_arrival_ns), t_j)) bump(l_.counters.late_inputs);
      if (!io::mode_uses(mode_, w.tracker)) {
        bump(l_.counters.tracker_mode_dropped);  // left out by the selected mode; not recorded either,
        continue;                               // so a replay of the recording still matches
      }
      est_.on_tracker(from_wire(w));
      if (l_.record_trackers && !l_.record_trackers->try_push(w)) bump(l_.counters.record_drops);
    }
  }
}

void OutputCycle::publish_snapshot(const OutputWire& last) noexcept {
  EstimatorSnapshot s;
  s.counters = est_.counters();
  s.calibration = est_.calibration();
  const Quat l = est_.lambda();
  s.lambda[0] = l.w(), s.lambda[1] = l.x(), s.lambda[2] = l.y(), s.lambda[3] = l.z();
  s.tracker_slow_sigma_arcsec = est_.measured_slow_sigma_rad().value_or(-kRadPerArcsec) * kArcsecPerRad;
  s.last = last;
  s.cycles = cycles_;
  s.tracker_mode = static_cast<std::uint8_t>(mode_);
  l_.snapshot.store(s);
}

void OutputCycle::step(std::int64_t j, CycleClock& clock) noexcept {
  const Timestamp t_j = instant(j), wake = wake_time(j);
  RuntimeHistograms& hist = l_.hist;
  RuntimeCounters& counters = l_.counters;
  const Timestamp woke = clock.now();
  hist.output_wake.record(woke - wake);
  apply_commands();
  feed(t_j, clock);
  const Timestamp fed = clock.now();
  hist.feed.record(fed - woke);
  const EstimatorOutput out = est_.output_at(t_j);
  const Timestamp predicted = clock.now();
  hist.predict.record(predicted - fed);
  hist.cycle_compute.record(predicted - woke);
  if (predicted > t_j) bump(counters.compute_overruns);
  // After a time sync the frames carry t_j on the flight computer's clock (flag bit 7);
  // output.csv and the recording stay on the daemon's timeline (replay reproduces them).
  EstimatorOutput on_bus = out;
  if (l_.time_sync.synced.load(std::memory_order_acquire)) {
    on_bus.t = out.t + Duration::from_ns(l_.time_sync.fc_minus_daemon_ns.load(std::memory_order_relaxed));
    on_bus.flags |= kFlagFcTime;
  }
  const io::OutputFrames frames = io::encode_output(on_bus, counter_, s_.codec);
  const Timestamp encoded = clock.now();
  hist.encode.record(encoded - predicted);
  clock.sleep_then_spin_until(t_j, s_.send_spin);
  const bool ok = l_.sink.send(frames);
  const Timestamp sent = clock.now();
  if (!ok) bump(counters.sink_failures);
  const Duration late = sent - t_j;
  hist.send_minus_tj.record(late);
  if (late > s_.send_deadline) bump(counters.deadline_misses);
  if (late > s_.rule.period / 2) bump(counters.missed_ticks);
  bump(counters.output_cycles);
  ++cycles_;
  OutputWire w = to_wire(out);
  w.counter = counter_;
  w.sent_ns = sent.ns();
  w.compute_ns = (predicted - woke).ns();
  w.wake_late_ns = (woke - wake).ns();
  if (!l_.outputs.try_push(w)) bump(counters.output_ring_drops);  // policy: drop newest, count
  publish_snapshot(w);
  ++counter_;
  const Timestamp done = clock.now();
  heartbeat(l_.health, done, done - woke);
}

void OutputCycle::run(std::int64_t first_j, Timestamp last_tj, const std::atomic<bool>& stop, CycleClock& clock) noexcept {
  l_.health.running.store(true, std::memory_order_relaxed);
  for (std::int64_t j = first_j; !stop.load(std::memory_order_acquire); ++j) {
    if (instant(j) > last_tj) break;
    clock.sleep_until(wake_time(j));
    if (stop.load(std::memory_order_acquire)) break;
    step(j, clock);
  }
  l_.health.running.store(false, std::memory_order_relaxed);
}

}  // namespace orientd
