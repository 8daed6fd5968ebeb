#include "daemon/housekeeping.hpp"

#include "daemon/can_housekeeping.hpp"
#include "daemon/can_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "config/orientd_config.hpp"
#include "daemon/state_file.hpp"
#include "daemon/clock.hpp"
#include "io/csv.hpp"

namespace orientd {

Housekeeping::Housekeeping(const RuntimeOptions& opt, const RuntimeCounters& counters, const RuntimeHistograms& hist,
                           const SnapshotSlot& snapshot, OutputRing& outputs, FrameRing& frames, RecordGyroRing& rec_gyro,
                           RecordTrackerRing& rec_trackers, const ThreadHealth& acq, const ThreadHealth& trk,
                           const ThreadHealth& out)
    : opt_(opt), counters_(counters), hist_(hist), snapshot_(snapshot), outputs_(outputs), frames_(frames),
      rec_gyro_(rec_gyro), rec_trackers_(rec_trackers), acq_(acq), trk_(trk), out_(out) {}

Housekeeping::~Housekeeping() {
  for (std::FILE* f : {output_csv_, rec_output_, rec_gyro_csv_, rec_trackers_csv_})
    if (f) std::fclose(f);
}

std::string Housekeeping::open_files(const EstimatorConfig& estimator_cfg) {
  ground_ = ground_fingerprint(estimator_cfg);
  if (!opt_.output_csv.empty()) {
    output_csv_ = std::fopen(opt_.output_csv.c_str(), "w");
    if (!output_csv_) return "cannot write " + opt_.output_csv;
    io::write_output_header(output_csv_);
  }
  if (opt_.record_dir.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(opt_.record_dir, ec);
  if (ec) return "cannot create " + opt_.record_dir + ": " + ec.message();
  const std::string d = opt_.record_dir + "/";
  OrientdConfig effective = opt_.config;
  effective.estimator = estimator_cfg;
  if (std::FILE* c = std::fopen((d + "config.toml").c_str(), "w")) {
    std::fputs("# Effective configuration of a live orientd run (estimator as it ran). Replay with:\n"
               "#   orientd replay --config config.toml --gyro gyro.csv --trackers trackers.csv --out replay.csv\n",
               c);
    std::fputs(to_toml(effective).c_str(), c);
    std::fclose(c);
  } else {
    return "cannot write " + d + "config.toml";
  }
  rec_output_ = std::fopen((d + "output.csv").c_str(), "w");
  rec_gyro_csv_ = std::fopen((d + "gyro.csv").c_str(), "w");
  rec_trackers_csv_ = std::fopen((d + "trackers.csv").c_str(), "w");
  if (!rec_output_ || !rec_gyro_csv_ || !rec_trackers_csv_) return "cannot write the recording in " + opt_.record_dir;
  io::write_output_header(rec_output_);
  io::write_gyro_header(rec_gyro_csv_);
  io::write_trackers_header(rec_trackers_csv_);
  return {};
}

void Housekeeping::set_world(const SimWorld* world, Timestamp t0) {
  world_ = world;
  t0_ = t0;
  next_status_ = t0 + opt_.config.run.status_interval;
  next_persist_ = t0 + opt_.config.persist.interval;
  if (world_) phases_ = PhaseTable(world_->data.phases, t0, opt_.config.run.duration);
  if (!world_ || opt_.record_dir.empty()) return;
  if (std::FILE* f = std::fopen((opt_.record_dir + "/truth.csv").c_str(), "w")) {
    io::write_truth_header(f);
    const Timestamp end = t0 + opt_.config.run.duration;
    for (const auto& t : world_->data.truth)
      if (t.t <= end) io::write_truth_row(f, t);
    std::fclose(f);
  }
}

void Housekeeping::on_output(const OutputWire& w) {
  if (++outputs_seen_ == 1) systemd_.ready();  // every thread runs and the first output is out
  last_ = w;
  sent_by_counter_[w.counter] = w.sent_ns;
  const EstimatorOutput o = from_wire(w);
  if (output_csv_) io::write_output_row(output_csv_, o);
  // A late frame set is reported with what made it late (throttled: the first 20, then counted).
  if (Duration::from_ns(w.sent_ns) - Duration::from_ns(w.t_ns) > opt_.config.run.send_deadline && late_reports_++ < 20)
    std::fprintf(stderr, "orientd: warning: output for t=%s sent %.3f ms late (wake-up %.3f ms late, compute %.3f ms)%s\n",
                 io::format_seconds(o.t).c_str(), static_cast<double>(w.sent_ns - w.t_ns) * 1e-6,
                 static_cast<double>(w.wake_late_ns) * 1e-6, static_cast<double>(w.compute_ns) * 1e-6,
                 late_reports_ == 20 ? "; further late outputs are only counted" : "");
  if (rec_output_) io::write_output_row(rec_output_, o);
  if (!world_ || o.source == OutputSource::kNone || world_->data.truth.empty()) return;
  // Truth rows sit on the output grid from t0: index by time, check the time matches exactly.
  const auto& truth = world_->data.truth;
  const std::int64_t p = Duration::from_seconds(1.0 / opt_.config.output.rate_hz).ns();
  const std::int64_t k = (o.t - truth.front().t).ns() / p;
  if (k < 0 || static_cast<std::size_t>(k) >= truth.size() || truth[static_cast<std::size_t>(k)].t != o.t) return;
  const auto& tr = truth[static_cast<std::size_t>(k)];
  const Vec3 att = log_rotvec(tr.q_inertial_from_body.conjugate() * o.q_inertial_from_body) / kRadPerArcsec;
  const Vec3 rate_axes = (o.omega_body_rad_s - tr.omega_body_rad_s) / kRadPerArcsec;
  const double rate = rate_axes.norm();
  phases_.add(o.t, att, rate_axes);
  for (ErrorSums* e : {&interval_, &total_}) {
    e->att_sq += att.cwiseProduct(att);
    e->rate_sq += rate * rate;
    ++e->n;
  }
}

void Housekeeping::check_health(Timestamp now) {
  const bool ok = healthy(now);
  if (!ok) ++unhealthy_checks_;
  systemd_.watchdog(now, ok);  // WATCHDOG=1 only while every real-time thread checks in
}

void Housekeeping::drain() {
  OutputWire w;
  while (outputs_.try_pop(w)) on_output(w);
  io::CanFrame f;
  char text[io::kMaxCanText];
  while (frames_.try_pop(f)) {
    if (!opt_.print_frames) continue;
    const std::size_t n = io::format_can_text(f, text, sizeof text);
    const double t_s = static_cast<double>(sent_by_counter_[f.data[0]]) * 1e-9;
    std::printf("(%.6f) out %.*s\n", t_s, static_cast<int>(n), text);
  }
  GyroSample g;
  while (rec_gyro_.try_pop(g))
    if (rec_gyro_csv_) io::write_gyro_row(rec_gyro_csv_, g, true);
  TrackerWire t;
  while (rec_trackers_.try_pop(t))
    if (rec_trackers_csv_) io::write_trackers_row(rec_trackers_csv_, from_wire(t), true);
}

Housekeeping::Health Housekeeping::health(Timestamp now) const {
  using Fault = Health::Fault;
  const std::int64_t limit = opt_.config.run.heartbeat_timeout.ns();
  const ThreadHealth* threads[] = {&acq_, &trk_, &out_};
  static constexpr const char* kStopped[] = {"acquisition thread stopped", "tracker thread stopped", "output thread stopped"};
  static constexpr const char* kSilent[] = {"acquisition thread silent", "tracker thread silent", "output thread silent"};
  for (int i = 0; i < 3; ++i) {
    const ThreadHealth& h = *threads[i];
    if (!h.running.load(std::memory_order_relaxed)) return {Fault::kThreadStopped, kStopped[i]};
    if (now.ns() - h.heartbeat_ns.load(std::memory_order_relaxed) > limit) return {Fault::kThreadSilent, kSilent[i]};
  }
  if (acq_.fault.load(std::memory_order_relaxed)) return {Fault::kTriggerLost, "trigger lost"};
  return {};
}

HousekeepingInputs Housekeeping::housekeeping_inputs(Timestamp now) const {
  HousekeepingInputs in;
  in.counters = counters_.load();
  in.snapshot = snapshot_.load();
  in.now = now;
  in.uptime = now - t0_;
  switch (health(now).fault) {
    case Health::Fault::kNone: in.health |= io::kHealthOk; break;
    case Health::Fault::kTriggerLost: in.health |= io::kHealthTriggerLost; break;
    case Health::Fault::kThreadStopped:
    case Health::Fault::kThreadSilent: in.health |= io::kHealthThreadSilent; break;
  }
  if (sync_ && sync_->synced.load(std::memory_order_acquire)) in.health |= io::kHealthTimeSynced;
  if (inputs_ && inputs_->bus_state() >= io::CanBusState::kErrorPassive) in.health |= io::kHealthCanErrorPassive;
  if (inputs_ && inputs_->bus_state() == io::CanBusState::kBusOff) in.health |= io::kHealthCanBusOff;
  if (last_persist_failed_) in.health |= io::kHealthPersistFailing;
  if (trackers_)
    for (int i = 0; i < 2; ++i) {
      in.tracker_last_arrival_ns[i] = trackers_->last_arrival_ns[i].load(std::memory_order_relaxed);
      in.tracker_last_valid[i] = trackers_->last_valid[i].load(std::memory_order_relaxed);
    }
  return in;
}

std::string Housekeeping::status_line(Timestamp now, bool final_line) const {
  const RuntimeCounterValues c = counters_.load();
  const LatencySummary send = hist_.send_minus_tj.summary();
  const ErrorSums& e = final_line ? total_ : interval_;
  char err[96] = "err -";
  if (e.n > 0) {
    const Vec3 rms = (e.att_sq / static_cast<double>(e.n)).cwiseSqrt();
    std::snprintf(err, sizeof err, "err att %.1f %.1f %.1f\" rate %.1f\"/s", rms.x(), rms.y(), rms.z(),
                  std::sqrt(e.rate_sq / static_cast<double>(e.n)));
  }
  const std::uint64_t losses = c.gyro_ring_drops + c.tracker_ring_drops + c.output_ring_drops + c.frame_ring_drops +
                               c.record_drops + c.missed_edges + c.gyro_read_failures + c.can_queue_full + c.can_write_errors;
  char b[512];
  std::snprintf(b, sizeof b,
                "# orientd %s%6.1f s | %s M=%d | %s | gyro %llu trk %llu out %llu | late %llu lost %llu miss %llu/%llu "
                "overrun %llu | send-tj p99.9 %.0f max %.0f us | %s",
                final_line ? "final " : "", (now - t0_).to_seconds(), to_string(static_cast<OutputSource>(last_.source)),
                last_.window, err, static_cast<unsigned long long>(c.gyro_edges),
                static_cast<unsigned long long>(c.tracker_samples), static_cast<unsigned long long>(c.output_cycles),
                static_cast<unsigned long long>(c.late_inputs), static_cast<unsigned long long>(losses),
                static_cast<unsigned long long>(c.deadline_misses), static_cast<unsigned long long>(c.missed_ticks),
                static_cast<unsigned long long>(c.compute_overruns), send.p999_us, send.max_us,
                final_line ? "" : (healthy(now) ? "healthy" : "UNHEALTHY: "));
  std::string line = b;
  if (final_line) return line;
  if (const char* why = unhealthy_reason(now)) return line + why;
  // Healthy for the watchdog, but output sets went out late since the last line: say so, so a
  // late set is never reported as plain "healthy".
  if (const std::uint64_t late = c.deadline_misses - misses_at_last_status_; late > 0) {
    std::snprintf(b, sizeof b, ", but %llu set%s sent > %.0f us after t_j since the last line", static_cast<unsigned long long>(late),
                  late == 1 ? "" : "s", opt_.config.run.send_deadline.to_seconds() * 1e6);
    line += b;
  }
  return line;
}

void Housekeeping::maybe_status(Timestamp now) {
  if (now < next_status_) return;
  while (next_status_ <= now) next_status_ += opt_.config.run.status_interval;
  const std::string line = status_line(now, false);
  if (opt_.print_status) std::printf("%s\n", line.c_str());
  systemd_.status(line.substr(line.find("orientd") + 8));
  std::fflush(stdout);
  interval_ = {};
  misses_at_last_status_ = counters_.load().deadline_misses;
}

std::string Housekeeping::render_status(bool json, Timestamp now) const {
  const EstimatorSnapshot snap = snapshot_.load();
  const RuntimeCounterValues c = counters_.load();
  const auto& cal = snap.calibration;
  const OutputWire& o = snap.last;
  // Before the first output cycle the threads have no heartbeat yet: "starting", not "silent".
  const bool starting = snap.cycles == 0 && now < t0_ + opt_.config.run.heartbeat_timeout;
  const char* why = starting ? "starting" : unhealthy_reason(now);
  const bool ok = why == nullptr;
  const double up_s = std::max(0.0, (now - t0_).to_seconds());
  const LatencySummary send = hist_.send_minus_tj.summary(), wake = hist_.trigger_wake.summary(),
                       out_wake = hist_.output_wake.summary();
  std::string s;
  char b[512];
  auto lat = [&](const char* name, const LatencySummary& l) {
    if (json)
      std::snprintf(b, sizeof b, "\"%s\": {\"count\": %llu, \"median_us\": %.1f, \"p99_us\": %.1f, \"p99_9_us\": %.1f, \"max_us\": %.1f}",
                    name, static_cast<unsigned long long>(l.count), l.median_us, l.p99_us, l.p999_us, l.max_us);
    else
      std::snprintf(b, sizeof b, "  %-14s median %.1f  p99 %.1f  p99.9 %.1f  max %.1f us (%llu)\n", name, l.median_us, l.p99_us,
                    l.p999_us, l.max_us, static_cast<unsigned long long>(l.count));
    return std::string(b);
  };
  const char* src = to_string(static_cast<OutputSource>(o.source));
  const bool t1 = o.flags & kFlagTracker1Valid, t2 = o.flags & kFlagTracker2Valid;
  double sa[3], sr[3];  // the estimator's own 1σ of the newest output, arcsec and arcsec/s
  for (int i = 0; i < 3; ++i) sa[i] = o.sigma_attitude_rad[i] / kRadPerArcsec, sr[i] = o.sigma_rate_rad_s[i] / kRadPerArcsec;
  if (json) {
    std::snprintf(b, sizeof b,
                  "{\"healthy\": %s, \"unhealthy_reason\": \"%s\", \"uptime_s\": %.1f, \"cycles\": %llu, \"source\": \"%s\", \"window\": %d, "
                  "\"epoch_age_s\": %.1f, \"flags\": %u, \"tracker1_in_epoch\": %s, \"tracker2_in_epoch\": %s,\n",
                  ok ? "true" : "false", ok ? "" : why, up_s, static_cast<unsigned long long>(snap.cycles), src, o.window,
                  static_cast<double>(o.epoch_age_ns) * 1e-9, o.flags, t1 ? "true" : "false", t2 ? "true" : "false");
    s += b;
    std::snprintf(b, sizeof b, " \"sigma_attitude_arcsec\": [%.2f, %.2f, %.2f], \"sigma_rate_arcsec_s\": [%.2f, %.2f, %.2f],\n",
                  sa[0], sa[1], sa[2], sr[0], sr[1], sr[2]);
    s += b;
    std::snprintf(b, sizeof b, " \"tracker_mode\": \"%s\", \"trackers\": [", to_string(static_cast<io::TrackerMode>(snap.tracker_mode)));
    s += b;
    const HousekeepingInputs hin = housekeeping_inputs(now);
    for (int i = 0; i < 2; ++i) {
      const std::int64_t at = hin.tracker_last_arrival_ns[i];
      std::snprintf(b, sizeof b, "%s{\"heard\": %s, \"age_s\": %.1f, \"valid\": %s}", i ? ", " : "", at ? "true" : "false",
                    at ? (now - Timestamp::from_ns(at)).to_seconds() : -1.0, hin.tracker_last_valid[i] ? "true" : "false");
      s += b;
    }
    s += "],\n";
    s += " \"calibration\": {";
    for (int i = 0; i < 3; ++i) {
      std::snprintf(b, sizeof b, "%s\"sensor%d\": {\"scale_per_rad_s\": %.9g, \"offset\": %.9g, \"offset_updates\": %u, \"scale_updates\": %u}",
                    i ? ", " : "", i + 1, cal.params.scale_per_rad_s[i], cal.params.offset[i], cal.offset_updates[i],
                    cal.scale_updates[i]);
      s += b;
    }
    std::snprintf(b, sizeof b, "},\n \"lambda\": [%.12f, %.12f, %.12f, %.12f],\n \"runtime_counters\": {", snap.lambda[0],
                  snap.lambda[1], snap.lambda[2], snap.lambda[3]);
    s += b;
    bool first = true;
#define ORIENTD_STATUS_JSON(name) \
  s += (first ? "\"" : ", \"") + std::string(#name) + "\": " + std::to_string(c.name), first = false;
    ORIENTD_RUNTIME_COUNTERS(ORIENTD_STATUS_JSON)
#undef ORIENTD_STATUS_JSON
    s += "},\n \"estimator_counters\": {";
    first = true;
#define ORIENTD_STATUS_JSON_E(name) \
  s += (first ? "\"" : ", \"") + std::string(#name) + "\": " + std::to_string(snap.counters.name), first = false;
    ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_STATUS_JSON_E)
#undef ORIENTD_STATUS_JSON_E
    s += "}";
    if (world_)  // simulator time 0 on the monotonic clock, and the run it was generated for
      s += ",\n \"sim_epoch_ns\": " + std::to_string(world_->t0.ns()) + ", \"sim_run_ns\": " + std::to_string(opt_.config.run.duration.ns());
    if (inputs_) s += ",\n \"time_sync\": " + inputs_->status(true, now);
    s += ",\n \"latency\": {" + lat("send_minus_tj", send) + ", " + lat("trigger_wake", wake) + ", " +
         lat("output_wake", out_wake) + "}}\n";
    return s;
  }
  std::snprintf(b, sizeof b,
                "orientd: %s%s, up %.1f s, %llu output cycles\n  output     source %s, window M=%d, newest tracker epoch %.1f s old, "
                "trackers in it: %s%s\n",
                ok ? "healthy" : starting ? "" : "UNHEALTHY: ", ok ? "" : why, up_s,
                static_cast<unsigned long long>(snap.cycles), src, o.window, static_cast<double>(o.epoch_age_ns) * 1e-9, t1 ? "1 " : "", t2 ? "2" : (t1 ? "" : "none"));
  s += b;
  if (sa[0] > 0.0 || sr[0] > 0.0) {
    std::snprintf(b, sizeof b, "  accuracy   1 sigma (body x, y, z): attitude %.2f %.2f %.2f arcsec, rate %.2f %.2f %.2f arcsec/s\n",
                  sa[0], sa[1], sa[2], sr[0], sr[1], sr[2]);
    s += b;
  }
  s += tracker_links_text(now, snap.tracker_mode);
  for (int i = 0; i < 3; ++i) {
    std::snprintf(b, sizeof b, "  sensor %d   k %.6f unit/(deg/s), b %.4f unit (%u offset, %u scale updates)\n", i + 1,
                  cal.params.scale_per_rad_s[i] * kRadPerDeg, cal.params.offset[i], cal.offset_updates[i], cal.scale_updates[i]);
    s += b;
  }
  std::snprintf(b, sizeof b, "  lambda     [%.9f, %.9f, %.9f, %.9f]\n  latency\n", snap.lambda[0], snap.lambda[1], snap.lambda[2],
                snap.lambda[3]);
  s += b;
  s += lat("send - t_j", send) + lat("trigger wake", wake) + lat("output wake", out_wake);
  if (inputs_) s += inputs_->status(false, now);
  s += "  runtime counters\n";
#define ORIENTD_STATUS_TEXT(name) \
  std::snprintf(b, sizeof b, "    %-24s %llu\n", #name, static_cast<unsigned long long>(c.name)), s += b;
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_STATUS_TEXT)
#undef ORIENTD_STATUS_TEXT
  s += "  estimator counters\n";
#define ORIENTD_STATUS_TEXT_E(name) \
  std::snprintf(b, sizeof b, "    %-24s %llu\n", #name, static_cast<unsigned long long>(snap.counters.name)), s += b;
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_STATUS_TEXT_E)
#undef ORIENTD_STATUS_TEXT_E
  return s;
}

std::string Housekeeping::tracker_links_text(Timestamp now, std::uint8_t mode) const {
  std::string s = std::string("  trackers   mode ") + to_string(static_cast<io::TrackerMode>(mode));
  const HousekeepingInputs in = housekeeping_inputs(now);
  char b[96];
  for (int i = 0; i < 2; ++i) {
    const std::int64_t at = in.tracker_last_arrival_ns[i];
    if (at == 0) std::snprintf(b, sizeof b, "; %d: nothing heard", i + 1);
    else
      std::snprintf(b, sizeof b, "; %d: last result %.1f s ago (%s)", i + 1, (now - Timestamp::from_ns(at)).to_seconds(),
                    in.tracker_last_valid[i] ? "valid" : "flagged invalid");
    s += b;
  }
  return s + "\n";
}

void Housekeeping::persist_now() {
  const EstimatorSnapshot snap = snapshot_.load();
  if (snap.cycles == 0) return;  // nothing computed yet: keep the file as it is
  PersistentState st;
  st.calibration = snap.calibration;
  st.lambda = quat_wxyz(snap.lambda[0], snap.lambda[1], snap.lambda[2], snap.lambda[3]);
  std::string err;
  last_persist_failed_ = !save_state_atomic(opt_.config.persist.path, st, ground_, err);
  if (!last_persist_failed_) {
    ++persist_saves_;
  } else if (persist_failures_++ < 5) {
    std::fprintf(stderr, "orientd: warning: calibration not saved: %s\n", err.c_str());
  }
}

void Housekeeping::maybe_persist(Timestamp now) {
  if (!opt_.config.persist.enabled || now < next_persist_) return;
  while (next_persist_ <= now) next_persist_ += opt_.config.persist.interval;
  persist_now();
}

void Housekeeping::finish(RunResult& r) {
  systemd_.stopping();
  if (opt_.config.persist.enabled) {
    persist_now();
    std::printf("# calibration saved %llu times to %s (%llu failures)\n", static_cast<unsigned long long>(persist_saves_),
                opt_.config.persist.path.c_str(), static_cast<unsigned long long>(persist_failures_));
  }
  if (total_.n > 0) {
    r.att_rms_arcsec = (total_.att_sq / static_cast<double>(total_.n)).cwiseSqrt();
    r.rate_rms_arcsec_s = std::sqrt(total_.rate_sq / static_cast<double>(total_.n));
  }
  r.truth_compared = total_.n;
  r.phase_table = phases_.render();
  for (std::FILE** f : {&output_csv_, &rec_output_, &rec_gyro_csv_, &rec_trackers_csv_}) {
    if (*f && std::fclose(*f) != 0) write_error_ = true;
    *f = nullptr;
  }
  if (write_error_) std::fprintf(stderr, "orientd: a write error occurred on an output or recording file\n");
  r.healthy = unhealthy_checks_ == 0;
  std::printf("%s (stopped by %s; %s)\n", status_line(monotonic_now(), true).c_str(), r.stop_reason.c_str(),
              r.healthy ? "healthy throughout" : "UNHEALTHY at some point");
}

}  // namespace orientd
