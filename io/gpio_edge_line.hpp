// One GPIO line's rising edges through libgpiod 1.6 (the kernel's v1 character-device uAPI): the
// data-ready line of the rate-sensor ADC. The kernel stamps each edge in its interrupt handler on
// CLOCK_MONOTONIC (kernels ≥ 5.7), the daemon's own timeline, so the stamp is the sample time.
// v1 events carry no sequence number: two edges before the IRQ thread runs are merged into one,
// so missed edges are found from gaps between stamps (by the acquisition loop), not here.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "pipeline/status.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace orientd::io {

struct GpioEdge {
  std::int64_t t_ns = 0;  // kernel timestamp, CLOCK_MONOTONIC
};

// Whether a kernel (its uname release, e.g. "6.1.0-28-amd64") stamps v1 GPIO line events on
// CLOCK_MONOTONIC: from 5.7 on; before, on CLOCK_REALTIME, which steps with NTP and would put the
// samples on another timeline. A release that does not parse is assumed new (the stamps are
// still checked against the monotonic clock as they arrive).
bool gpio_events_on_monotonic(std::string_view kernel_release);

class GpioEdgeLine {
 public:
  static constexpr int kMaxBatch = 16;  // libgpiod 1.6 reads at most 16 events per call

  GpioEdgeLine() = default;
  ~GpioEdgeLine();
  GpioEdgeLine(const GpioEdgeLine&) = delete;
  GpioEdgeLine& operator=(const GpioEdgeLine&) = delete;

  // Opens chip `chip_path` (e.g. /dev/gpiochip0) and requests rising-edge events on `offset`
  // as `consumer`. Success on success, or a failure of one line naming the chip, the line and the reason.
  Status open(const std::string& chip_path, int offset, const char* consumer);
  // Readable when edges are queued (poll it; reading with nothing queued would block).
  int fd() const { return fd_; }
  // Reads the queued edges (call when fd() is readable): up to `max` (≤ kMaxBatch) into `out`.
  // Returns the count, or -1 on a read error (errno in last_errno()). No allocation.
  int read(GpioEdge* out, int max) noexcept;
  int last_errno() const { return last_errno_; }

 private:
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
  int fd_ = -1;
  int last_errno_ = 0;
};

}  // namespace orientd::io
