#include "daemon/sources/gpio_trigger.hpp"

#include <poll.h>

#include <cerrno>

#include "daemon/rt/clock.hpp"

namespace orientd {

TriggerSource::Result GpioTrigger::wait(Timestamp& edge_time) {
  while (true) {
    while (batch_next_ < batch_size_) {
      const Timestamp t = Timestamp::from_ns(batch_[batch_next_++].t_ns);
      if (t < not_before_) continue;
      edge_time = t;
      return Result::kEdge;
    }
    pollfd fds[2] = {{stop_fd_, POLLIN, 0}, {line_.fd(), POLLIN, 0}};
    const timespec ts = to_timespec(timeout_);
    const int n = ppoll(fds, 2, &ts, nullptr);
    if (fds[0].revents & POLLIN) return Result::kStop;
    if (n == 0) return Result::kTimeout;
    if (n < 0) return errno == EINTR ? Result::kTimeout : Result::kError;
    if (fds[1].revents & (POLLERR | POLLHUP | POLLNVAL)) return Result::kError;
    const int got = line_.read(batch_, io::GpioEdgeLine::kMaxBatch);
    if (got <= 0) return Result::kError;
    // Stamped on our clock, an edge is never later than the moment it is read. A later one is on
    // another clock (CLOCK_REALTIME: a pre-5.7 kernel or a changed event clock): no sample time.
    const Timestamp read_at = monotonic_now();
    for (int i = 0; i < got; ++i)
      if (Timestamp::from_ns(batch_[i].t_ns) > read_at + Duration::from_ms(1)) return batch_size_ = 0, Result::kError;
    batch_size_ = got;
    batch_next_ = 0;
  }
}

}  // namespace orientd
