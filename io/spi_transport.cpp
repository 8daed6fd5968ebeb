#include "io/spi_transport.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace orientd::io {

Status SpidevTransport::open(const std::string& path, int mode, std::uint32_t speed_hz) {
  if (mode < 0 || mode > 3) return Status::failure(path + ": SPI mode must be 0..3");
  fd_.reset(::open(path.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd_.valid()) return Status::failure("cannot open " + path + ": " + std::strerror(errno));
  const std::uint8_t m = static_cast<std::uint8_t>(mode), bits = 8;
  if (ioctl(fd_.get(), SPI_IOC_WR_MODE, &m) < 0) return Status::failure(path + ": cannot set SPI mode " + std::to_string(mode) + ": " + std::strerror(errno));
  if (ioctl(fd_.get(), SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) return Status::failure(path + ": cannot set 8-bit words: " + std::strerror(errno));
  if (ioctl(fd_.get(), SPI_IOC_WR_MAX_SPEED_HZ, &speed_hz) < 0)
    return Status::failure(path + ": cannot set " + std::to_string(speed_hz) + " Hz: " + std::strerror(errno));
  speed_hz_ = speed_hz;
  return {};
}

bool SpidevTransport::transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t frame_bytes, std::size_t frames) noexcept {
  if (frames == 0 || frames > kMaxFrames) return false;
  spi_ioc_transfer t[kMaxFrames];
  std::memset(t, 0, sizeof t);
  for (std::size_t i = 0; i < frames; ++i) {
    t[i].tx_buf = reinterpret_cast<std::uintptr_t>(tx + i * frame_bytes);
    t[i].rx_buf = reinterpret_cast<std::uintptr_t>(rx + i * frame_bytes);
    t[i].len = static_cast<std::uint32_t>(frame_bytes);
    t[i].speed_hz = speed_hz_;
    t[i].bits_per_word = 8;
    t[i].cs_change = i + 1 < frames ? 1 : 0;  // release chip select between frames, not after the last
  }
  // SPI_IOC_MESSAGE(n) with a run-time n (the macro's array type would be a VLA in C++).
  const unsigned long request = _IOC(_IOC_WRITE, SPI_IOC_MAGIC, 0, frames * sizeof(spi_ioc_transfer));
  if (ioctl(fd_.get(), request, t) < 0) {
    last_errno_ = errno;
    return false;
  }
  return true;
}

}  // namespace orientd::io
