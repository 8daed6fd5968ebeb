#include "daemon/runtime.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <latch>
#include <limits>
#include <sstream>
#include <thread>

#include "daemon/adc_gyro_source.hpp"
#include "daemon/can_housekeeping.hpp"
#include "daemon/can_inputs.hpp"
#include "daemon/can_reopen.hpp"
#include "daemon/can_trackers.hpp"
#include "daemon/clock.hpp"
#include "daemon/gpio_trigger.hpp"
#include "daemon/housekeeping.hpp"
#include "daemon/instance_lock.hpp"
#include "io/unique_fd.hpp"
#include "daemon/rings.hpp"
#include "daemon/rt_setup.hpp"
#include "daemon/sd_notify.hpp"
#include "daemon/serial_trackers.hpp"
#include "daemon/sim_sources.hpp"
#include "daemon/state_file.hpp"
#include "daemon/status_socket.hpp"
#include "io/socketcan.hpp"
#include "pipeline/estimator.hpp"

namespace orientd {
namespace {

constexpr std::size_t kStackPrefault = 256 * 1024;

// The stdout sink: frames go to housekeeping, which prints them. Edge policy: drop newest and
// count (frame_ring_drops); a lost text line never delays the output thread.
class FrameRingSink final : public OutputSink {
 public:
  FrameRingSink(FrameRing& ring, std::atomic<std::uint64_t>& drops) : ring_(ring), drops_(drops) {}
  bool send(const io::OutputFrames& f) noexcept override {
    for (std::size_t i = 0; i < f.count; ++i)
      if (!ring_.try_push(f.frames[i])) bump(drops_);
    return true;
  }

 private:
  FrameRing& ring_;
  std::atomic<std::uint64_t>& drops_;
};

// SocketCAN: each frame written once, non-blocking; a full queue or an error is counted and the
// rest of the set is still tried (a receiver drops an incomplete set by its counter and CRC).
class CanSink final : public OutputSink {
 public:
  CanSink(io::CanSocket& sock, CanSocketHandoff& handoff, RuntimeCounters& c) : sock_(sock), handoff_(handoff), c_(c) {}
  bool send(const io::OutputFrames& f) noexcept override {
    // A socket housekeeping re-opened after the interface failed: adopt it (daemon/can_reopen.hpp).
    if (const int fresh = handoff_.fresh.exchange(-1, std::memory_order_acq_rel); fresh >= 0)
      handoff_.retired.store(sock_.exchange(fresh), std::memory_order_release);
    bool all = true;
    for (std::size_t i = 0; i < f.count; ++i) {
      const auto r = sock_.write(f.frames[i]);
      if (r == io::CanSocket::Write::kOk) continue;
      all = false;
      bump(r == io::CanSocket::Write::kQueueFull ? c_.can_queue_full : c_.can_write_errors);
    }
    return all;
  }

 private:
  io::CanSocket& sock_;
  CanSocketHandoff& handoff_;
  RuntimeCounters& c_;
};

class NullSink final : public OutputSink {
 public:
  bool send(const io::OutputFrames&) noexcept override { return true; }
};

const char* signal_name(int sig) { return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "signal"; }

// Keys SIGHUP may change while running: read only by housekeeping. Everything else is fixed at
// start-up (threads, rings, sources, estimator) and needs a restart.
bool reloadable(const std::string& key) {
  return key == "run.status_interval_s" || key == "run.heartbeat_timeout_s" || key == "persist.interval_s";
}

// SIGHUP: re-reads the config file; applies the reloadable keys that changed, refuses the rest.
void reload_config(const std::string& path, const std::vector<std::string>& overrides, OrientdConfig& live) {
  const ConfigResult r = path.empty() ? load_config_text(embedded_default_config(), "<built-in default.toml>", overrides)
                                      : load_config_file(path, overrides);
  if (!r.ok()) {
    std::fprintf(stderr, "orientd: SIGHUP: %s not reloaded (%zu error(s)); first: %s\n", path.c_str(), r.errors.size(),
                 r.errors.front().format().c_str());
    return;
  }
  // Compare key by key through the TOML writer (one line per key, "key = value  # unit").
  auto lines = [](const OrientdConfig& c) {
    std::vector<std::pair<std::string, std::string>> out;
    std::string section, text = to_toml(c), line;
    std::istringstream in(text);
    while (std::getline(in, line)) {
      if (line.size() > 2 && line.front() == '[') section = line.substr(1, line.size() - 2);
      const auto eq = line.find(" = ");
      if (eq == std::string::npos) continue;
      std::string value = line.substr(eq + 3);
      if (const auto hash = value.rfind("  # "); hash != std::string::npos) value.resize(hash);  // the unit comment
      out.emplace_back(section + "." + line.substr(0, eq), value);
    }
    return out;
  };
  const auto old_l = lines(live), new_l = lines(r.config);
  int applied = 0, refused = 0;
  for (std::size_t i = 0; i < old_l.size() && i < new_l.size(); ++i) {
    if (old_l[i].second == new_l[i].second) continue;
    const std::string& key = old_l[i].first;
    if (reloadable(key)) {
      ++applied;
      std::fprintf(stderr, "orientd: SIGHUP: %s = %s applied\n", key.c_str(), new_l[i].second.c_str());
    } else {
      ++refused;
      std::fprintf(stderr, "orientd: SIGHUP: %s changed but is fixed at start-up: refused (restart to apply)\n", key.c_str());
    }
  }
  live.run.status_interval = r.config.run.status_interval;
  live.run.heartbeat_timeout = r.config.run.heartbeat_timeout;
  live.persist.interval = r.config.persist.interval;
  std::fprintf(stderr, "orientd: SIGHUP: reloaded %s: %d applied, %d refused\n", path.empty() ? "the built-in default" : path.c_str(),
               applied, refused);
}

}  // namespace

struct Runtime::Impl {
  RuntimeOptions opt;
  OrientdConfig& cfg = opt.config;
  FeedRule rule;    // which inputs each cycle uses (pipeline/feed_rule.hpp)
  Duration period;  // rule.period

  // Shared state; each field's writer is named.
  std::atomic<bool> stop{false};          // housekeeping (or the output thread at the end)
  std::atomic<bool> go{false};            // housekeeping, once set-up is done
  std::atomic<bool> abort_start{false};   // housekeeping, when set-up refuses
  std::atomic<bool> output_done{false};   // output thread
  int stop_fd = -1;                       // eventfd: wakes threads blocked in poll
  RuntimeCounters counters;
  RuntimeHistograms hist;
  ThreadHealth acq_health, trk_health, out_health;
  SnapshotSlot snapshot;

  // Rings (allocated at start-up, never resized). Policies are stated where each is pushed.
  std::unique_ptr<GyroRing> gyro_ring = std::make_unique<GyroRing>();
  std::unique_ptr<TrackerRing> tracker_ring = std::make_unique<TrackerRing>();
  std::unique_ptr<OutputRing> output_ring = std::make_unique<OutputRing>();
  std::unique_ptr<FrameRing> frame_ring = std::make_unique<FrameRing>();
  std::unique_ptr<RecordGyroRing> record_gyro = std::make_unique<RecordGyroRing>();
  std::unique_ptr<RecordTrackerRing> record_trackers = std::make_unique<RecordTrackerRing>();
  std::unique_ptr<ControlRing> control_ring = std::make_unique<ControlRing>();
  TimeSyncSlot time_sync;                 // housekeeping → output, trackers: the flight computer's clock
  TrackerLinkState tracker_link_state;    // trackers → housekeeping
  io::TrackerMode tracker_mode = io::TrackerMode::kBoth;  // output thread (command 0x04)
  std::unique_ptr<TrackerIntake> tracker_intake;          // serial and CAN tracker links
  CalibrationState ground_calibration{};  // what "reset calibration" goes back to
  Quat ground_lambda = quat_identity();
  bool recording = false;

  std::unique_ptr<SimWorld> world;
  InstanceLock status_lock, state_lock;  // held for the whole run
  EstimatorConfig estimator_cfg;
  std::unique_ptr<Estimator> est;
  std::unique_ptr<TriggerSource> trigger;
  std::unique_ptr<GyroSource> gyro_src;
  std::unique_ptr<TrackerSource> tracker_src;
  std::unique_ptr<OutputSink> sink;
  io::CanSocket can_socket;
  CanSocketHandoff can_handoff;  // re-opened output sockets, housekeeping → output thread
  io::GpioEdgeLine gpio_line;
  io::SerialPort tracker_ports[2];
  io::SpidevTransport spi;
  std::unique_ptr<io::Ads8688> adc;
  io::OutputCodecConfig codec;
  std::int64_t first_j = 0;
  Timestamp last_tj;
  Timestamp t_start;

  SetupStep setup[3];

  explicit Impl(RuntimeOptions o) : opt(std::move(o)) {
    rule = feed_rule(cfg);
    period = rule.period;
  }

  static void heartbeat(ThreadHealth& h, Timestamp now, Duration cycle) {
    h.heartbeat_ns.store(now.ns(), std::memory_order_relaxed);
    raise_to(h.worst_cycle_ns, cycle.ns());
  }

  // Common thread start: set-up, report, wait for the go (or the abort).
  bool thread_start(int index, const ThreadConfig& tc, const char* name, std::latch& ready) {
    name_thread(name);
    setup[index] = apply_thread_config(tc, name);
    prefault_stack(kStackPrefault);
    ready.count_down();
    go.wait(false, std::memory_order_acquire);
    if (abort_start.load(std::memory_order_acquire)) return false;
    if (opt.on_rt_loop_start) opt.on_rt_loop_start();
    return true;
  }

  void acquisition_loop(ThreadHealth& h) {
    const Duration gyro_period = Duration::from_seconds(1.0 / cfg.estimator.gyro.nominal_rate_hz);
    Timestamp last_edge;
    bool have_last = false;
    h.running.store(true, std::memory_order_relaxed);
    while (true) {
      Timestamp edge;
      const auto r = trigger->wait(edge);
      if (r == TriggerSource::Result::kStop) break;
      const Timestamp woke = monotonic_now();
      if (r == TriggerSource::Result::kTimeout || r == TriggerSource::Result::kError) {
        // Trigger lost: a fault until the next edge; the thread itself stays alive.
        h.fault.store(true, std::memory_order_relaxed);
        if (r == TriggerSource::Result::kTimeout) {
          bump(counters.trigger_timeouts);
        } else {
          bump(counters.trigger_errors);
          sleep_until(woke + Duration::from_ms(10));  // a failing source is not retried in a busy loop
        }
        heartbeat(h, monotonic_now(), Duration{});
        have_last = false;  // the gap across a loss is not counted again as missed edges
        continue;
      }
      h.fault.store(false, std::memory_order_relaxed);
      hist.trigger_wake.record(woke - edge);
      bump(counters.gyro_edges);
      if (have_last && edge - last_edge > gyro_period * 3 / 2) {
        bump(counters.trigger_gaps);
        const std::int64_t lost = ((edge - last_edge).ns() + gyro_period.ns() / 2) / gyro_period.ns() - 1;
        bump(counters.missed_edges, static_cast<std::uint64_t>(lost > 0 ? lost : 0));
      }
      last_edge = edge;
      have_last = true;
      GyroSample s;
      if (!gyro_src->read(edge, s)) {
        bump(counters.gyro_read_failures);
      } else if (!gyro_ring->try_push(GyroEntry{s, monotonic_now()})) {
        bump(counters.gyro_ring_drops);  // policy: drop the newest sample, count it
      }
      const Timestamp done = monotonic_now();
      hist.acquisition_exec.record(done - woke);
      heartbeat(h, done, done - woke);
    }
    h.running.store(false, std::memory_order_relaxed);
  }

  void tracker_loop(ThreadHealth& h) {
    h.running.store(true, std::memory_order_relaxed);
    while (!stop.load(std::memory_order_acquire)) {
      // The source's descriptors each pass: a link that failed drops out of the set.
      pollfd fds[1 + TrackerSource::kMaxFds] = {{stop_fd, POLLIN, 0}};
      int src_fds[TrackerSource::kMaxFds];
      const int n_src = tracker_src->fds(src_fds, TrackerSource::kMaxFds);
      for (int i = 0; i < n_src; ++i) fds[1 + i] = {src_fds[i], POLLIN, 0};
      const nfds_t nfds = static_cast<nfds_t>(1 + n_src);
      const Timestamp now = monotonic_now();
      Duration wait = tracker_src->next_due() - now;
      if (wait > Duration::from_ms(100)) wait = Duration::from_ms(100);  // heartbeat at least 10 Hz
      if (wait < Duration{}) wait = Duration{};
      const timespec ts = to_timespec(wait);
      ppoll(fds, nfds, &ts, nullptr);
      if (stop.load(std::memory_order_acquire)) break;
      const Timestamp woke = monotonic_now();
      TrackerSample s;
      while (tracker_src->take(woke, s)) {
        bump(counters.tracker_samples);
        const auto k = static_cast<std::size_t>(s.tracker == 2 ? 1 : 0);
        tracker_link_state.last_valid[k].store(s.valid, std::memory_order_relaxed);
        tracker_link_state.last_arrival_ns[k].store(s.t_arrival.ns(), std::memory_order_relaxed);
        if (!tracker_ring->try_push(TrackerEntry{to_wire(s), monotonic_now()}))
          bump(counters.tracker_ring_drops);  // policy: drop the newest result, count it
      }
      const Timestamp done = monotonic_now();
      heartbeat(h, done, done - woke);
    }
    h.running.store(false, std::memory_order_relaxed);
  }

  // Feeds every input the output at t_j may use, by the feed rule (pipeline/feed_rule.hpp), so a
  // recording replays to the same outputs; an input the previous cycle should have had is late.
  void feed(Timestamp tj) {
    while (true) {
      const GyroEntry* g = gyro_ring->front();
      const TrackerEntry* t = tracker_ring->front();
      const bool g_ok = g && rule.may_use(g->sample.t, tj);
      const bool t_ok = t && rule.may_use(Timestamp::from_ns(t->sample.t_arrival_ns), tj);
      if (!g_ok && !t_ok) break;
      if (g_ok && (!t_ok || FeedRule::gyro_first(g->sample.t, Timestamp::from_ns(t->sample.t_arrival_ns)))) {
        const GyroSample s = g->sample;
        // Timed when taken, not at the cycle's wake-up: a sample pushed while this cycle feeds
        // would otherwise show a negative transit.
        hist.ring_transit.record(monotonic_now() - g->pushed);
        gyro_ring->pop();
        if (rule.late_for(s.t, tj)) bump(counters.late_inputs);
        const Timestamp before = monotonic_now();
        est->on_gyro(s);
        hist.gyro_sample.record(monotonic_now() - before);
        if (recording && !record_gyro->try_push(s)) bump(counters.record_drops);  // policy: drop newest, count
      } else {
        const TrackerWire w = t->sample;
        tracker_ring->pop();
        if (rule.late_for(Timestamp::from_ns(w.t_arrival_ns), tj)) bump(counters.late_inputs);
        if (!io::mode_uses(tracker_mode, w.tracker)) {
          bump(counters.tracker_mode_dropped);  // left out by the selected mode; not recorded either,
          continue;                            // so a replay of the recording still matches
        }
        est->on_tracker(from_wire(w));
        if (recording && !record_trackers->try_push(w)) bump(counters.record_drops);
      }
    }
  }

  void publish_snapshot(const OutputWire& last, std::uint64_t cycles) {
    EstimatorSnapshot s;
    s.counters = est->counters();
    s.calibration = est->calibration();
    const Quat l = est->lambda();
    s.lambda[0] = l.w(), s.lambda[1] = l.x(), s.lambda[2] = l.y(), s.lambda[3] = l.z();
    s.last = last;
    s.cycles = cycles;
    s.tracker_mode = static_cast<std::uint8_t>(tracker_mode);
    snapshot.store(s);
  }

  // Flight-computer commands, between cycles: the output thread owns the estimator.
  void apply_commands() {
    ControlCommand c;
    while (control_ring->try_pop(c)) {
      bool ok = true;
      switch (c.kind) {
        case ControlCommand::kResetCalibration: ok = est->import_calibration(ground_calibration); break;
        case ControlCommand::kSetLambda:
          ok = est->set_lambda(ground_lambda * exp_rotvec(Vec3(c.rotvec_rad[0], c.rotvec_rad[1], c.rotvec_rad[2])));
          break;
        case ControlCommand::kSelectMode: tracker_mode = c.mode; break;
      }
      bump(ok ? counters.commands_applied : counters.commands_refused);
    }
  }

  void output_loop(ThreadHealth& h) {
    const Duration lead = cfg.run.compute_lead, deadline = cfg.run.send_deadline;
    std::uint8_t counter = 0;
    std::uint64_t cycles = 0;
    h.running.store(true, std::memory_order_relaxed);
    for (std::int64_t j = first_j; !stop.load(std::memory_order_acquire); ++j) {
      const Timestamp tj = rule.instant(j);
      if (tj > last_tj) break;
      const Timestamp wake = tj - lead;
      sleep_until(wake);
      if (stop.load(std::memory_order_acquire)) break;
      const Timestamp woke = monotonic_now();
      hist.output_wake.record(woke - wake);
      apply_commands();
      feed(tj);
      const Timestamp fed = monotonic_now();
      hist.feed.record(fed - woke);
      const EstimatorOutput out = est->output_at(tj);
      const Timestamp predicted = monotonic_now();
      hist.predict.record(predicted - fed);
      hist.cycle_compute.record(predicted - woke);
      if (predicted > tj) bump(counters.compute_overruns);
      // After a time sync the frames carry t_j on the flight computer's clock (flag bit 7);
      // output.csv and the recording stay on the daemon's timeline (replay reproduces them).
      EstimatorOutput on_bus = out;
      if (time_sync.synced.load(std::memory_order_acquire)) {
        on_bus.t = out.t + Duration::from_ns(time_sync.fc_minus_daemon_ns.load(std::memory_order_relaxed));
        on_bus.flags |= kFlagFcTime;
      }
      const io::OutputFrames frames = io::encode_output(on_bus, counter, codec);
      const Timestamp encoded = monotonic_now();
      hist.encode.record(encoded - predicted);
      sleep_then_spin_until(tj, cfg.run.send_spin);
      const bool ok = sink->send(frames);
      const Timestamp sent = monotonic_now();
      if (!ok) bump(counters.sink_failures);
      const Duration late = sent - tj;
      hist.send_minus_tj.record(late);
      if (late > deadline) bump(counters.deadline_misses);
      if (late > period / 2) bump(counters.missed_ticks);
      bump(counters.output_cycles);
      ++cycles;
      OutputWire w = to_wire(out);
      w.counter = counter;
      w.sent_ns = sent.ns();
      w.compute_ns = (predicted - woke).ns();
      w.wake_late_ns = (woke - wake).ns();
      if (!output_ring->try_push(w)) bump(counters.output_ring_drops);  // policy: drop newest, count
      publish_snapshot(w, cycles);
      ++counter;
      const Timestamp done = monotonic_now();
      heartbeat(h, done, done - woke);
    }
    h.running.store(false, std::memory_order_relaxed);
    output_done.store(true, std::memory_order_release);
  }

  void request_stop() {
    stop.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    if (stop_fd >= 0 && write(stop_fd, &one, sizeof one) < 0) {
      // The eventfd counter cannot overflow with one write; nothing else can fail here.
    }
  }

  // Housekeeping, each pass with io.output = "can": write errors from the output thread are a
  // failed socket (a queue full is not); a new one is opened with back-off and handed over
  // (daemon/can_reopen.hpp), and the one it replaced is closed here, off the real-time thread.
  void maintain_output_socket(ReopenBackoff& backoff, std::uint64_t& errors_seen, Timestamp now) {
    if (const int old = can_handoff.retired.exchange(-1, std::memory_order_acq_rel); old >= 0) close(old);
    const std::uint64_t errors = counters.can_write_errors.load(std::memory_order_relaxed);
    if (errors != errors_seen) errors_seen = errors, backoff.failed(now);
    else backoff.maybe_settled(now);
    if (can_handoff.fresh.load(std::memory_order_acquire) >= 0 || can_handoff.retired.load(std::memory_order_acquire) >= 0)
      return;
    io::CanSocket s;
    if (reopen_if_due(backoff, now, "CAN output", counters.can_reopens, counters.can_reopen_failures,
                      [&] { return s.open(cfg.can.interface, cfg.can.fd); }))
      can_handoff.fresh.store(s.release(), std::memory_order_release);
  }
};

Runtime::Runtime(RuntimeOptions o) : impl_(std::make_unique<Impl>(std::move(o))) {}
Runtime::~Runtime() {
  if (impl_ && impl_->stop_fd >= 0) close(impl_->stop_fd);
}
const RuntimeHistograms& Runtime::histograms() const { return impl_->hist; }

namespace {
sigset_t stop_signals() {
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGTERM);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGHUP);
  return sigs;
}
}  // namespace

bool block_stop_signals() {
  const sigset_t sigs = stop_signals();
  return pthread_sigmask(SIG_BLOCK, &sigs, nullptr) == 0;
}

namespace {

// Simulates the run on a start-up thread while this one watches the signals (blocked, read from
// sig_fd) and tells systemd that start-up is progressing: the world of a 2 h run takes tens of
// seconds here and minutes on a slow or emulated machine. Returns null, with the signal's name in
// `stop`, when SIGTERM or SIGINT came first; the generation then ends within a few ms.
std::unique_ptr<SimWorld> generate_world_until_signal(const OrientdConfig& cfg, int sig_fd, std::string& stop) {
  std::atomic<bool> cancel{false};
  std::atomic<bool> finished{false};
  const int done_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);  // wakes the wait below; optional
  std::unique_ptr<SimWorld> world;
  const Timestamp started = monotonic_now();
  std::fprintf(stderr, "orientd: simulating %.0f s of sensor data before the run starts\n", cfg.run.duration.to_seconds());
  std::thread gen([&] {
    world = make_sim_world(cfg, cfg.run.duration, &cancel);
    finished.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    if (done_fd >= 0) (void)!write(done_fd, &one, sizeof one);
  });
  SystemdNotifier systemd;
  while (!finished.load(std::memory_order_acquire)) {
    systemd.starting(Duration::from_seconds(30.0), "simulating the run's sensor data");
    pollfd pfds[2] = {{sig_fd, POLLIN, 0}, {done_fd, POLLIN, 0}};  // a negative fd is skipped
    poll(pfds, 2, done_fd >= 0 ? 5000 : 50);
    if (pfds[0].revents & POLLIN) {
      signalfd_siginfo si{};
      // SIGHUP (reload) means nothing before the run: the config is the one just loaded.
      if (read(sig_fd, &si, sizeof si) == static_cast<ssize_t>(sizeof si) && si.ssi_signo != SIGHUP) {
        stop = signal_name(static_cast<int>(si.ssi_signo));
        cancel.store(true, std::memory_order_relaxed);
        break;
      }
    }
  }
  gen.join();
  if (done_fd >= 0) close(done_fd);
  if (cancel.load(std::memory_order_relaxed)) return nullptr;
  std::fprintf(stderr, "orientd: sensor data simulated in %.1f s\n", (monotonic_now() - started).to_seconds());
  return world;
}

}  // namespace

RunResult Runtime::run() {
  Impl& m = *impl_;
  RunResult result;
  auto fail = [&](const std::string& msg) {
    std::fprintf(stderr, "orientd: %s\n", msg.c_str());
    result.exit_code = 1;
    result.stop_reason = "setup";
    return result;
  };

  // Signals arrive through signalfd in housekeeping only: block them before any thread exists
  // (threads inherit the mask).
  if (!block_stop_signals()) return fail("cannot block SIGTERM/SIGINT");
  const sigset_t sigs = stop_signals();
  const io::UniqueFd sig_fd_owner(signalfd(-1, &sigs, SFD_CLOEXEC | SFD_NONBLOCK));  // closed on every return
  const int sig_fd = sig_fd_owner.get();
  if (sig_fd < 0) return fail(std::string("signalfd: ") + std::strerror(errno));
  m.stop_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (m.stop_fd < 0) return fail(std::string("eventfd: ") + std::strerror(errno));

  // One daemon per status socket and state file, decided before either is touched.
  if (m.cfg.status.enabled)
    if (const std::string e = m.status_lock.take(m.cfg.status.socket); !e.empty()) return fail(e);
  if (m.cfg.persist.enabled)
    if (const std::string e = m.state_lock.take(m.cfg.persist.path); !e.empty()) return fail(e);

  // Devices first: a missing one fails start-up before the long set-up steps.
  if (m.cfg.io.output == OutputSinkKind::kCan)
    if (const std::string e = m.can_socket.open(m.cfg.can.interface, m.cfg.can.fd); !e.empty())
      return fail("io.output = \"can\": " + e);
  if (m.cfg.io.trigger == TriggerKind::kGpio) {
    utsname un{};
    if (uname(&un) == 0 && !io::gpio_events_on_monotonic(un.release))
      return fail(std::string("io.trigger = \"gpio\": kernel ") + un.release +
                                 " stamps GPIO edges on CLOCK_REALTIME (before 5.7), which steps with the wall clock; "
                                 "the sample times need CLOCK_MONOTONIC: run a kernel 5.7 or later");
    if (const std::string e = m.gpio_line.open(m.cfg.gpio.chip, m.cfg.gpio.line, "orientd"); !e.empty())
      return fail("io.trigger = \"gpio\": " + e);
  }
  m.tracker_intake = std::make_unique<TrackerIntake>(m.cfg.tracker_link, m.time_sync, m.counters);
  if (m.cfg.io.trackers == TrackerSourceKind::kCan) {
    auto src = std::make_unique<CanTrackerSource>(m.cfg.tracker_link, *m.tracker_intake, m.counters);
    if (const std::string e = src->open(); !e.empty()) return fail("io.trackers = \"can\": " + e);
    m.tracker_src = std::move(src);
  }
  if (m.cfg.io.trackers == TrackerSourceKind::kSerial)
    for (int i = 0; i < 2; ++i)
      if (const std::string e = m.tracker_ports[i].open(i == 0 ? m.cfg.tracker_link.device1 : m.cfg.tracker_link.device2,
                                                       m.cfg.tracker_link.baud);
          !e.empty())
        return fail("io.trackers = \"serial\": tracker " + std::to_string(i + 1) + ": " + e);
  if (m.cfg.io.gyro == GyroSourceKind::kAds8688) {
    if (const std::string e = m.spi.open(m.cfg.adc.device, 1, static_cast<std::uint32_t>(m.cfg.adc.speed_hz)); !e.empty())
      return fail("io.gyro = \"ads8688\": " + e);
    m.adc = std::make_unique<io::Ads8688>(m.spi);
    if (const std::string e = m.adc->init(to_ads8688(m.cfg.adc.range)); !e.empty())
      return fail("io.gyro = \"ads8688\": " + m.cfg.adc.device + ": " + e);
  }
  // The built-in simulator pre-computes the run (allocation happens here, not on a real-time thread).
  const bool sim = m.cfg.io.gyro == GyroSourceKind::kSim || m.cfg.io.trackers == TrackerSourceKind::kSim;
  if (sim) {
    std::string stop;
    m.world = generate_world_until_signal(m.cfg, sig_fd, stop);
    if (!m.world) {
      // SIGTERM/SIGINT while the run was being simulated: a clean stop, nothing was started.
      std::fprintf(stderr, "orientd: %s during start-up: stopped before the run began\n", stop.c_str());
      result.stop_reason = stop;
      return result;
    }
    m.estimator_cfg = m.world->data.config;  // the file's estimator config with the simulator's ground Λ and tracker accuracies
  } else {
    m.estimator_cfg = m.cfg.estimator;  // all hardware: the config file describes the hardware
  }
  m.est = make_estimator(m.estimator_cfg);
  if (!m.est) return fail("unknown estimator kind");
  m.ground_calibration = m.est->calibration();
  m.ground_lambda = m.estimator_cfg.fusion.lambda_ground;
  if (m.cfg.persist.enabled) {
    // A saved calibration for these ground values replaces them; anything wrong with the file is
    // one warning and the ground values, never a failed start.
    PersistentState st;
    std::string why;
    switch (load_state(m.cfg.persist.path, m.estimator_cfg, st, why)) {
      case StateLoad::kLoaded:
        if (m.est->import_calibration(st.calibration) && m.est->set_lambda(st.lambda)) {
          std::fprintf(stderr, "orientd: calibration restored from %s (%u/%u/%u offset and %u/%u/%u scale updates)\n",
                       m.cfg.persist.path.c_str(), st.calibration.offset_updates[0], st.calibration.offset_updates[1],
                       st.calibration.offset_updates[2], st.calibration.scale_updates[0], st.calibration.scale_updates[1],
                       st.calibration.scale_updates[2]);
        } else {
          m.est = make_estimator(m.estimator_cfg);
          std::fprintf(stderr, "orientd: warning: the estimator refused the saved calibration; starting from the ground values\n");
        }
        break;
      case StateLoad::kMissing:
        std::fprintf(stderr, "orientd: no saved calibration at %s: starting from the ground values\n", m.cfg.persist.path.c_str());
        break;
      case StateLoad::kRejected: {
        // Kept, not overwritten by the first save: it may hold a calibration a person wants back
        // (e.g. one written by a newer version).
        std::string e;
        const std::string aside = set_aside_rejected(m.cfg.persist.path, e);
        std::fprintf(stderr, "orientd: warning: ignoring %s; kept as %s; starting from the ground values\n", why.c_str(),
                     aside.empty() ? e.c_str() : aside.c_str());
        break;
      }
      case StateLoad::kUnreadable:
        std::fprintf(stderr, "orientd: warning: %s: left alone and not saved over; starting from the ground values\n", why.c_str());
        break;
    }
  }
  m.codec.base_id = static_cast<std::uint32_t>(m.cfg.can.output_base_id);
  m.codec.fd = m.cfg.can.fd;
  m.recording = !m.opt.record_dir.empty();

  Housekeeping hk(m.opt, m.counters, m.hist, m.snapshot, *m.output_ring, *m.frame_ring, *m.record_gyro,
                  *m.record_trackers, m.acq_health, m.trk_health, m.out_health);
  if (const std::string e = hk.open_files(m.estimator_cfg); !e.empty()) return fail(e);

  std::vector<std::string> warnings;
  if (m.cfg.threads.lock_memory)
    if (const SetupStep s = lock_all_memory(); !s.ok) warnings.push_back(s.message);
  if (const SetupStep s = pin_to_cpu(m.cfg.threads.housekeeping_cpu, "housekeeping"); !s.ok) warnings.push_back(s.message);

  std::latch ready(3);
  std::thread acq([&] {
    if (m.thread_start(0, m.cfg.threads.acquisition, "acquisition", ready)) m.acquisition_loop(m.acq_health);
  });
  std::thread trk([&] {
    if (m.thread_start(1, m.cfg.threads.trackers, "trackers", ready)) m.tracker_loop(m.trk_health);
  });
  std::thread out([&] {
    if (m.thread_start(2, m.cfg.threads.output, "output", ready)) m.output_loop(m.out_health);
  });
  ready.wait();
  for (const auto& s : m.setup)
    if (!s.ok) warnings.push_back(s.message);
  auto join_all = [&] {
    acq.join();
    trk.join();
    out.join();
  };
  if (!warnings.empty()) {
    for (const auto& w : warnings) std::fprintf(stderr, "orientd: %s: %s\n", m.opt.require_rt ? "error" : "warning", w.c_str());
    if (m.opt.require_rt) {
      m.abort_start.store(true, std::memory_order_release);
      m.go.store(true, std::memory_order_release);
      m.go.notify_all();
      join_all();
      result.exit_code = 1;
      result.stop_reason = "setup";
      std::fprintf(stderr, "orientd: refusing to start without real-time privileges (--require-rt)\n");
      return result;
    }
  }

  // The timeline: the first output instant shortly after now; simulator time 0 half a sample
  // period after the instant before it (sim_edge_phase), so truth rows land on the t_j grid, no
  // edge falls on a t_j, and the first output is the first t_j after the first sample (as in
  // replay).
  const Timestamp now = monotonic_now() + Duration::from_ms(300);
  m.first_j = m.rule.first_index_at_or_after(now);
  const Timestamp t_first = m.rule.instant(m.first_j);
  const Timestamp t0 = t_first - m.period + sim_edge_phase(m.cfg);
  if (m.world) shift_sim_world(*m.world, t0);
  // run.duration_s = 0 (hardware sources only): until a signal stops it.
  m.last_tj = m.cfg.run.duration.ns() == 0 ? Timestamp::from_ns(std::numeric_limits<std::int64_t>::max() / 2)
                                           : t_first + m.cfg.run.duration;
  const bool gpio = m.cfg.io.trigger == TriggerKind::kGpio;
  if (gpio) m.trigger = std::make_unique<GpioTrigger>(m.gpio_line, m.stop_fd, m.cfg.gpio.timeout, monotonic_now());
  else m.trigger = std::make_unique<TimerTrigger>(t0, m.estimator_cfg.gyro.nominal_rate_hz, m.stop);
  if (m.adc) m.gyro_src = std::make_unique<AdcGyroSource>(*m.adc, static_cast<std::uint32_t>(m.cfg.adc.speed_hz));
  else m.gyro_src = std::make_unique<SimGyroSource>(*m.world, gpio);
  if (m.cfg.io.trackers == TrackerSourceKind::kSerial) {
    io::SerialPort* ports[2] = {&m.tracker_ports[0], &m.tracker_ports[1]};
    m.tracker_src = std::make_unique<SerialTrackerSource>(ports, *m.tracker_intake, m.counters);
  } else if (m.cfg.io.trackers == TrackerSourceKind::kSim) {
    m.tracker_src = std::make_unique<SimTrackerSource>(*m.world);
  }
  if (m.cfg.io.output == OutputSinkKind::kStdout) m.sink = std::make_unique<FrameRingSink>(*m.frame_ring, m.counters.frame_ring_drops);
  else if (m.cfg.io.output == OutputSinkKind::kCan) m.sink = std::make_unique<CanSink>(m.can_socket, m.can_handoff, m.counters);
  else m.sink = std::make_unique<NullSink>();
  hk.set_world(m.world.get(), t_first);
  hk.set_links(&m.tracker_link_state, &m.time_sync);
  result.started = true;
  m.go.store(true, std::memory_order_release);
  m.go.notify_all();

  CanInputs can_inputs(m.cfg, m.counters, *m.control_ring, m.time_sync);
  const bool inputs = m.cfg.io.output == OutputSinkKind::kCan && m.cfg.can.inputs;
  if (inputs) {
    if (const std::string e = can_inputs.open(); !e.empty()) std::fprintf(stderr, "orientd: warning: no CAN inputs: %s\n", e.c_str());
    else hk.set_can_inputs(&can_inputs);
  }
  CanHousekeeping can_hk(m.cfg.can, m.counters, m.ground_calibration, m.ground_lambda);
  bool hk_frames = m.cfg.io.output == OutputSinkKind::kCan && m.cfg.can.housekeeping;
  if (hk_frames) {
    if (const std::string e = can_hk.open(); !e.empty()) {
      std::fprintf(stderr, "orientd: warning: no CAN housekeeping set: %s\n", e.c_str());
      hk_frames = false;
    }
    can_hk.start(t_first + Duration::from_ms(50));  // between output sets (t_j + 50 ms)
  }
  StatusServer status_server;
  if (m.cfg.status.enabled)
    if (const std::string e = status_server.open(m.cfg.status.socket); !e.empty())
      std::fprintf(stderr, "orientd: warning: no status socket: %s\n", e.c_str());

  // Housekeeping: the calling thread, until the run ends or a signal arrives.
  pollfd pfds[3] = {{sig_fd, POLLIN, 0}, {status_server.fd(), POLLIN, 0}, {inputs ? can_inputs.fd() : -1, POLLIN, 0}};
  pollfd& pfd = pfds[0];
  std::size_t next_scripted = 0;
  const bool can_out = m.cfg.io.output == OutputSinkKind::kCan;
  ReopenBackoff out_reopen;
  std::uint64_t out_errors_seen = 0;
  while (true) {
    pfds[2].fd = inputs ? can_inputs.fd() : -1;  // it changes when the inputs' socket is re-opened
    poll(pfds, 3, 20);  // a negative fd is skipped
    // POLLERR too: a failed interface reports its error once, and a socket left unread would
    // make every poll return at once.
    if (pfds[2].revents & (POLLIN | POLLERR)) can_inputs.drain(monotonic_now());
    // Every pass, not only when readable: clients past their time are dropped here.
    status_server.serve(monotonic_now(), [&](bool json) { return hk.render_status(json, monotonic_now()); });
    m.counters.status_clients_dropped.store(status_server.dropped(), std::memory_order_relaxed);
    if (pfd.revents & POLLIN) {
      signalfd_siginfo si{};
      if (read(sig_fd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
        if (si.ssi_signo == SIGHUP) {
          reload_config(m.opt.config_path, m.opt.config_overrides, m.cfg);
        } else {
          result.stop_reason = signal_name(static_cast<int>(si.ssi_signo));
          break;
        }
      }
    }
    hk.drain();
    if (m.output_done.load(std::memory_order_acquire)) {
      result.stop_reason = "duration";
      break;
    }
    const Timestamp t = monotonic_now();
    for (; next_scripted < m.opt.scripted_commands.size() && t >= t_first + m.opt.scripted_commands[next_scripted].first; ++next_scripted)
      if (!m.control_ring->try_push(m.opt.scripted_commands[next_scripted].second)) bump(m.counters.control_ring_drops);
    // Health once the first cycles had time to run (heartbeats start with the loops).
    if (t > t_first + m.cfg.run.heartbeat_timeout) hk.check_health(t);
    hk.maybe_status(t);
    hk.maybe_persist(t);
    if (hk_frames && can_hk.due(t)) can_hk.send(hk.housekeeping_inputs(t));
    if (inputs) can_inputs.maintain(t);
    if (hk_frames) can_hk.maintain(t);
    if (can_out) m.maintain_output_socket(out_reopen, out_errors_seen, t);
  }
  m.request_stop();
  join_all();
  hk.drain();
  for (std::atomic<int>* left : {&m.can_handoff.fresh, &m.can_handoff.retired})
    if (const int fd = left->exchange(-1); fd >= 0) close(fd);
  result.counters = m.counters.load();
  auto worst_us = [](const ThreadHealth& h) { return static_cast<double>(h.worst_cycle_ns.load(std::memory_order_relaxed)) * 1e-3; };
  result.worst_cycle_us_acquisition = worst_us(m.acq_health);
  result.worst_cycle_us_trackers = worst_us(m.trk_health);
  result.worst_cycle_us_output = worst_us(m.out_health);
  result.estimator = m.snapshot.load();
  result.run_s = (monotonic_now() - t_first).to_seconds();
  hk.finish(result);
  std::fflush(stdout);
  return result;
}

}  // namespace orientd
