#include "io/gpio_edge_line.hpp"

#include <gpiod.h>

#include <cerrno>
#include <cstring>

namespace orientd::io {

bool gpio_events_on_monotonic(std::string_view release) {
  // "MAJOR.MINOR[.PATCH][-extra]"
  auto number = [&](std::size_t& i, int& out) {
    const std::size_t start = i;
    out = 0;
    while (i < release.size() && release[i] >= '0' && release[i] <= '9' && i - start < 6) out = out * 10 + (release[i++] - '0');
    return i > start;
  };
  std::size_t i = 0;
  int major = 0, minor = 0;
  if (!number(i, major) || i >= release.size() || release[i++] != '.' || !number(i, minor)) return true;
  return major > 5 || (major == 5 && minor >= 7);
}

GpioEdgeLine::~GpioEdgeLine() {
  if (line_) gpiod_line_release(line_);
  if (chip_) gpiod_chip_close(chip_);
}

Status GpioEdgeLine::open(const std::string& chip_path, int offset, const char* consumer) {
  const std::string what = chip_path + " line " + std::to_string(offset);
  chip_ = gpiod_chip_open(chip_path.c_str());
  if (!chip_) return Status::failure("cannot open GPIO chip " + chip_path + ": " + std::strerror(errno));
  if (offset < 0 || static_cast<unsigned>(offset) >= gpiod_chip_num_lines(chip_))
    return Status::failure(what + ": the chip has lines 0.." + std::to_string(gpiod_chip_num_lines(chip_) - 1));
  line_ = gpiod_chip_get_line(chip_, static_cast<unsigned>(offset));
  if (!line_) return Status::failure(what + ": " + std::strerror(errno));
  if (gpiod_line_request_rising_edge_events(line_, consumer) != 0) {
    const int e = errno;
    line_ = nullptr;  // not requested: nothing to release
    return Status::failure(what + ": cannot request rising-edge events: " + std::strerror(e) + (e == EBUSY ? " (line in use by another consumer)" : ""));
  }
  fd_ = gpiod_line_event_get_fd(line_);
  if (fd_ < 0) return Status::failure(what + ": no event file descriptor");
  return {};
}

int GpioEdgeLine::read(GpioEdge* out, int max) noexcept {
  gpiod_line_event ev[kMaxBatch];
  if (max > kMaxBatch) max = kMaxBatch;
  const int n = gpiod_line_event_read_multiple(line_, ev, static_cast<unsigned>(max));
  if (n < 0) {
    last_errno_ = errno;
    return -1;
  }
  for (int i = 0; i < n; ++i) out[i].t_ns = static_cast<std::int64_t>(ev[i].ts.tv_sec) * 1000000000 + ev[i].ts.tv_nsec;
  return n;
}

}  // namespace orientd::io
