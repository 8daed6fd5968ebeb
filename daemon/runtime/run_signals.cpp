#include "daemon/runtime/run_signals.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "daemon/rt/clock.hpp"
#include "daemon/services/sd_notify.hpp"
#include "io/unique_fd.hpp"

namespace orientd {

sigset_t run_signals() {
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGTERM);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGHUP);
  return sigs;
}

const char* signal_name(int sig) { return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "signal"; }

bool block_stop_signals() {
  const sigset_t sigs = run_signals();
  return pthread_sigmask(SIG_BLOCK, &sigs, nullptr) == 0;
}

std::unique_ptr<SimWorld> generate_world_until_signal(const OrientdConfig& cfg, int sig_fd, std::string& stop) {
  std::atomic<bool> cancel{false};
  std::atomic<bool> finished{false};
  const io::UniqueFd done_fd(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK));  // wakes the wait below; optional
  std::unique_ptr<SimWorld> world;
  const Timestamp started = monotonic_now();
  std::fprintf(stderr, "orientd: simulating %.0f s of sensor data before the run starts\n", cfg.run.duration.to_seconds());
  std::thread gen([&] {
    world = make_sim_world(cfg, cfg.run.duration, &cancel);
    finished.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    if (done_fd.valid()) (void)!write(done_fd.get(), &one, sizeof one);
  });
  SystemdNotifier systemd;
  while (!finished.load(std::memory_order_acquire)) {
    systemd.starting(Duration::from_seconds(30.0), "simulating the run's sensor data");
    pollfd pfds[2] = {{sig_fd, POLLIN, 0}, {done_fd.get(), POLLIN, 0}};  // a negative fd is skipped
    poll(pfds, 2, done_fd.valid() ? 5000 : 50);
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
  if (cancel.load(std::memory_order_relaxed)) return nullptr;
  std::fprintf(stderr, "orientd: sensor data simulated in %.1f s\n", (monotonic_now() - started).to_seconds());
  return world;
}

}  // namespace orientd
