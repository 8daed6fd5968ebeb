#include "daemon/runtime/tracker_cycle.hpp"

#include <poll.h>

namespace orientd {

Duration TrackerCycle::wait_limit(Timestamp now) const noexcept {
  const Duration wait = l_.source.next_due() - now;
  return wait > kMaxWait ? kMaxWait : wait < Duration{} ? Duration{} : wait;
}

void TrackerCycle::wait(int stop_fd, CycleClock& clock) const noexcept {
  // The source's descriptors each pass: a link that failed drops out of the set.
  pollfd fds[1 + TrackerSource::kMaxFds] = {{stop_fd, POLLIN, 0}};
  int src_fds[TrackerSource::kMaxFds];
  const int n_src = l_.source.fds(src_fds, TrackerSource::kMaxFds);
  for (int i = 0; i < n_src; ++i) fds[1 + i] = {src_fds[i], POLLIN, 0};
  const timespec ts = to_timespec(wait_limit(clock.now()));
  ppoll(fds, static_cast<nfds_t>(1 + n_src), &ts, nullptr);
}

void TrackerCycle::step(CycleClock& clock) noexcept {
  const Timestamp woke = clock.now();
  TrackerSample s;
  while (l_.source.take(woke, s)) {
    bump(l_.counters.tracker_samples);
    const auto k = static_cast<std::size_t>(s.tracker == 2 ? 1 : 0);
    l_.link_state.last_valid[k].store(s.valid, std::memory_order_relaxed);
    l_.link_state.last_arrival_ns[k].store(s.t_arrival.ns(), std::memory_order_relaxed);
    if (!l_.results.try_push(TrackerEntry{to_wire(s), clock.now()}))
      bump(l_.counters.tracker_ring_drops);  // policy: drop the newest result, count it
  }
  const Timestamp done = clock.now();
  heartbeat(l_.health, done, done - woke);
}

void TrackerCycle::run(int stop_fd, const std::atomic<bool>& stop, CycleClock& clock) noexcept {
  l_.health.running.store(true, std::memory_order_relaxed);
  while (!stop.load(std::memory_order_acquire)) {
    wait(stop_fd, clock);
    if (stop.load(std::memory_order_acquire)) break;
    step(clock);
  }
  l_.health.running.store(false, std::memory_order_relaxed);
}

}  // namespace orientd
