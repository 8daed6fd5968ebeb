// io.trigger = "gpio": the acquisition thread is woken by the data-ready line's rising edges.
// Each edge's kernel timestamp is the sample time. Waits in ppoll on the line and the runtime's
// stop eventfd, so shutdown never waits for an edge; no edge within gpio.timeout_s is a timeout
// (trigger lost: counted, and the acquisition thread reports the fault until edges return).
// An edge stamped after the moment it is read is not on CLOCK_MONOTONIC: the batch is a trigger
// error (start-up already refuses kernels before 5.7, which stamp on CLOCK_REALTIME).
#pragma once

#include "daemon/sources/sources.hpp"
#include "io/gpio_edge_line.hpp"

namespace orientd {

class GpioTrigger final : public TriggerSource {
 public:
  // Edges stamped before `not_before` (queued by the kernel while the daemon was starting) are
  // discarded: they belong to no sample the run will read.
  GpioTrigger(io::GpioEdgeLine& line, int stop_fd, Duration timeout, Timestamp not_before)
      : line_(line), stop_fd_(stop_fd), timeout_(timeout), not_before_(not_before) {}
  Result wait(Timestamp& edge_time) override;

 private:
  io::GpioEdgeLine& line_;
  int stop_fd_;
  Duration timeout_;
  Timestamp not_before_;
  // Edges read in one batch, handed out one per wait() (a late wake-up takes them at once).
  io::GpioEdge batch_[io::GpioEdgeLine::kMaxBatch];
  int batch_size_ = 0;
  int batch_next_ = 0;
};

}  // namespace orientd
