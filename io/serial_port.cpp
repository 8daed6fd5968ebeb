#include "io/serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace orientd::io {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return B0;
  }
}

}  // namespace

Status SerialPort::open(const std::string& path, int baud) {
  if (!supported_baud(baud)) return Status::failure(path + ": unsupported speed " + std::to_string(baud));
  fd_.reset(::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd_.valid()) return Status::failure("cannot open " + path + ": " + std::strerror(errno));
  termios t{};
  if (tcgetattr(fd_.get(), &t) != 0) return Status::failure(path + " is not a serial line: " + std::strerror(errno));
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cflag |= CLOCAL | CREAD | CS8;
  // VMIN = 1 with O_NONBLOCK: an empty line reads as EAGAIN, so a read of 0 bytes is end-of-file
  // (hang-up). With VMIN = 0 the two would look the same.
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed_of(baud)) != 0 || cfsetospeed(&t, speed_of(baud)) != 0 || tcsetattr(fd_.get(), TCSANOW, &t) != 0)
    return Status::failure(path + ": cannot configure 8N1 raw at " + std::to_string(baud) + " baud: " + std::strerror(errno));
  tcflush(fd_.get(), TCIFLUSH);  // bytes from before the daemon started belong to no result it can time
  return {};
}

long SerialPort::read(std::uint8_t* buf, std::size_t n) noexcept {
  const ssize_t r = ::read(fd_.get(), buf, n);
  if (r > 0) return static_cast<long>(r);
  if (r == 0) {
    // Non-blocking with VMIN = 1, an empty line is EAGAIN: end-of-file is a hang-up.
    last_errno_ = EPIPE;
    return -1;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  last_errno_ = errno;
  return -1;
}

}  // namespace orientd::io
