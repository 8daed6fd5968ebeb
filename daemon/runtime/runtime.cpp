#include "daemon/runtime/runtime.hpp"

#include <sys/signalfd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <latch>
#include <thread>

#include "daemon/rt/cycle_clock.hpp"
#include "daemon/rt/rt_setup.hpp"
#include "daemon/rt/runtime_shared.hpp"
#include "daemon/runtime/acquisition_cycle.hpp"
#include "daemon/runtime/estimator_setup.hpp"
#include "daemon/runtime/run_monitor.hpp"
#include "daemon/runtime/output_cycle.hpp"
#include "daemon/runtime/supervisor.hpp"
#include "daemon/runtime/tracker_cycle.hpp"
#include "daemon/runtime/wiring.hpp"
#include "io/unique_fd.hpp"

namespace orientd {
namespace {

constexpr std::size_t kStackPrefault = 256 * 1024;

}  // namespace

// One run's state, in the order it is set up: signals, devices, the simulated world, the
// estimator and the files; then the threads (each waits for the go), the timeline and the
// cycles; then the supervisor until the end.
struct Runtime::Impl {
  RuntimeOptions opt;
  OrientdConfig& cfg = opt.config;  // SIGHUP changes its reloadable keys (supervisor only)
  RuntimeShared shared;
  io::UniqueFd sig_fd;
  Wiring wiring;
  EstimatorConfig estimator_cfg;
  RunEstimator est;
  std::unique_ptr<RunMonitor> hk;  // what the supervisor keeps and reports
  Timeline tl;
  std::unique_ptr<AcquisitionCycle> acq_cycle;
  std::unique_ptr<TrackerCycle> trk_cycle;
  std::unique_ptr<OutputCycle> out_cycle;
  MonotonicClock acq_clock, trk_clock, out_clock;  // one per thread: nothing shared
  std::latch ready{3};  // the threads' set-up done (outlives their count_down)
  std::thread threads[3];
  Status setup[3];

  explicit Impl(RuntimeOptions o) : opt(std::move(o)) {}

  bool fail(RunResult& result, const std::string& msg) {
    std::fprintf(stderr, "orientd: %s\n", msg.c_str());
    result.exit_code = 1;
    result.stop_reason = "setup";
    return false;
  }

  // Everything before the threads; false (result filled in) when the run cannot start.
  bool open(RunResult& result) {
    // Signals arrive through signalfd in the supervisor only: block them before any thread
    // exists (threads inherit the mask).
    if (!block_stop_signals()) return fail(result, "cannot block SIGTERM/SIGINT");
    const sigset_t sigs = run_signals();
    sig_fd.reset(signalfd(-1, &sigs, SFD_CLOEXEC | SFD_NONBLOCK));
    if (!sig_fd.valid()) return fail(result, std::string("signalfd: ") + std::strerror(errno));
    if (!shared.stop_fd.valid()) return fail(result, "eventfd: cannot create the stop event");
    // Devices first: a missing one fails start-up before the long set-up steps.
    if (const Status s = open_devices(cfg, shared, wiring); !s) return fail(result, s.message());
    estimator_cfg = cfg.estimator;  // all hardware: the config file describes the hardware
    // The built-in simulator pre-computes the run (allocation happens here, not on a real-time thread).
    if (cfg.io.gyro == GyroSourceKind::kSim || cfg.io.trackers == TrackerSourceKind::kSim) {
      std::string stop;
      wiring.world = generate_world_until_signal(cfg, sig_fd.get(), stop);
      if (!wiring.world) {
        // SIGTERM/SIGINT while the run was being simulated: a clean stop, nothing was started.
        std::fprintf(stderr, "orientd: %s during start-up: stopped before the run began\n", stop.c_str());
        result.stop_reason = stop;
        return false;
      }
      estimator_cfg = wiring.world->data.config;  // the file's estimator config with the simulator's ground Λ and tracker accuracies
    }
    est = make_run_estimator(cfg, estimator_cfg);
    if (!est.estimator) return fail(result, "unknown estimator kind");
    hk = std::make_unique<RunMonitor>(opt, shared);
    if (const Status s = hk->open_files(estimator_cfg); !s) return fail(result, s.message());
    return true;
  }

  // Common thread start: set-up, report, wait for the go (or the abort).
  bool thread_start(int index, const ThreadConfig& tc, const char* name) {
    name_thread(name);
    setup[index] = apply_thread_config(tc, name);
    prefault_stack(kStackPrefault);
    ready.count_down();
    shared.go.wait(false, std::memory_order_acquire);
    if (shared.abort_start.load(std::memory_order_acquire)) return false;
    if (opt.on_rt_loop_start) opt.on_rt_loop_start();
    return true;
  }

  // The three real-time threads, each set up and waiting for the go. Returns the set-up steps
  // that failed (memory locking, pinning, scheduling), as messages.
  std::vector<std::string> start_threads() {
    std::vector<std::string> warnings;
    if (cfg.threads.lock_memory)
      if (const Status s = lock_all_memory(); !s) warnings.push_back(s.message());
    if (const Status s = pin_to_cpu(cfg.threads.housekeeping_cpu, "supervisor"); !s) warnings.push_back(s.message());
    threads[0] = std::thread([&] {
      if (thread_start(0, cfg.threads.acquisition, "acquisition")) acq_cycle->run(acq_clock);
    });
    threads[1] = std::thread([&] {
      if (thread_start(1, cfg.threads.trackers, "trackers")) trk_cycle->run(shared.stop_fd.get(), shared.stop, trk_clock);
    });
    threads[2] = std::thread([&] {
      if (!thread_start(2, cfg.threads.output, "output")) return;
      out_cycle->run(tl.first_j, tl.last_tj, shared.stop, out_clock);
      shared.output_done.store(true, std::memory_order_release);
    });
    ready.wait();
    for (const Status& s : setup)
      if (!s) warnings.push_back(s.message());
    return warnings;
  }

  // The timeline starts shortly after now; the sources and the cycles are connected to it.
  void connect() {
    tl = make_timeline(cfg, feed_rule(cfg), monotonic_now() + Duration::from_ms(300));
    if (wiring.world) shift_sim_world(*wiring.world, tl.t0);
    connect_sources(cfg, estimator_cfg, tl, shared, wiring);
    RuntimeShared& sh = shared;
    const Duration gyro_period = Duration::from_seconds(1.0 / estimator_cfg.gyro.nominal_rate_hz);
    acq_cycle = std::make_unique<AcquisitionCycle>(
        gyro_period, AcquisitionCycleLinks{*wiring.trigger, *wiring.gyro, *sh.gyro_ring, sh.counters, sh.hist, sh.acq_health});
    trk_cycle = std::make_unique<TrackerCycle>(
        TrackerCycleLinks{*wiring.trackers, *sh.tracker_ring, sh.tracker_link_state, sh.counters, sh.trk_health});
    const bool recording = !opt.record_dir.empty();
    out_cycle = std::make_unique<OutputCycle>(
        OutputCycleSettings::from(cfg, est.ground_calibration, est.ground_lambda), *est.estimator,
        OutputCycleLinks{*sh.gyro_ring, *sh.tracker_ring, *sh.control_ring, *sh.output_ring,
                         recording ? sh.record_gyro.get() : nullptr, recording ? sh.record_trackers.get() : nullptr,
                         *wiring.sink, sh.time_sync, sh.snapshot, sh.counters, sh.hist, sh.out_health});
    hk->set_world(wiring.world.get(), tl.t_first);
  }

  void go() {
    shared.go.store(true, std::memory_order_release);
    shared.go.notify_all();
  }
  void join_all() {
    for (std::thread& t : threads)
      if (t.joinable()) t.join();
  }

  void collect(RunResult& result) {
    result.counters = shared.counters.load();
    auto worst_us = [](const ThreadHealth& h) { return static_cast<double>(h.worst_cycle_ns.load(std::memory_order_relaxed)) * 1e-3; };
    result.worst_cycle_us_acquisition = worst_us(shared.acq_health);
    result.worst_cycle_us_trackers = worst_us(shared.trk_health);
    result.worst_cycle_us_output = worst_us(shared.out_health);
    result.estimator = shared.snapshot.load();
    result.run_s = (monotonic_now() - tl.t_first).to_seconds();
    hk->finish(result);
  }
};

Runtime::Runtime(RuntimeOptions o) : impl_(std::make_unique<Impl>(std::move(o))) {}
Runtime::~Runtime() = default;
const RuntimeHistograms& Runtime::histograms() const { return impl_->shared.hist; }

RunResult Runtime::run() {
  Impl& m = *impl_;
  RunResult result;
  if (!m.open(result)) return result;
  const std::vector<std::string> warnings = m.start_threads();
  for (const auto& w : warnings) std::fprintf(stderr, "orientd: %s: %s\n", m.opt.require_rt ? "error" : "warning", w.c_str());
  if (!warnings.empty() && m.opt.require_rt) {
    m.shared.abort_start.store(true, std::memory_order_release);
    m.go();
    m.join_all();
    result.exit_code = 1;
    result.stop_reason = "setup";
    std::fprintf(stderr, "orientd: refusing to start without real-time privileges (--require-rt)\n");
    return result;
  }
  m.connect();
  result.started = true;
  m.go();

  const std::unique_ptr<Services> services = open_services(m.cfg, m.shared, m.est.ground_calibration, m.est.ground_lambda, m.tl);
  if (services->inputs_opened) m.hk->set_can_inputs(&services->can_inputs);
  Supervisor supervisor(m.opt, m.shared, *m.hk, *services, m.sig_fd.get(), m.tl.t_first);
  result.stop_reason = supervisor.run();

  m.shared.request_stop();
  m.join_all();
  m.hk->drain();
  supervisor.finish();
  m.collect(result);
  std::fflush(stdout);
  return result;
}

}  // namespace orientd
