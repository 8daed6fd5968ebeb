// A serial line in raw mode through termios (RS-422/485 transceivers look like any UART to
// Linux): 8N1, no flow control, no line discipline, non-blocking reads. Also works on a
// pseudo-terminal, which is how the tests drive it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/unique_fd.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` at `baud` (one of kSupportedBauds). Success on success, or a failure of one line why.
  Status open(const std::string& path, int baud);
  int fd() const { return fd_.get(); }
  // Reads what is there, never blocks: bytes read, 0 when nothing is waiting, -1 on an error
  // (errno in last_errno(); EIO or EPIPE when the line hung up, e.g. the other end of a pty closed).
  long read(std::uint8_t* buf, std::size_t n) noexcept;
  int last_errno() const { return last_errno_; }

 private:
  UniqueFd fd_;
  int last_errno_ = 0;
};

// The speeds a tracker link may use (Linux termios B* constants).
inline constexpr int kSupportedBauds[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000,
                                          921600, 1000000, 1152000, 1500000, 2000000, 2500000, 3000000, 4000000};
constexpr bool supported_baud(int baud) {
  for (const int b : kSupportedBauds)
    if (b == baud) return true;
  return false;
}

}  // namespace orientd::io
