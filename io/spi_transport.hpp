// Full-duplex SPI as a sequence of chip-select frames. The ADC driver talks only to this
// interface: spidev on the board, a fake device model in the tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/unique_fd.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

class SpiTransport {
 public:
  virtual ~SpiTransport() = default;
  // `frames` frames of `frame_bytes` each: tx and rx are frames × frame_bytes long; chip select
  // is released between frames. false on a transfer error. Never allocates.
  virtual bool transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t frame_bytes, std::size_t frames) noexcept = 0;
};

// /dev/spidevB.C through the kernel's spidev ioctl interface.
class SpidevTransport final : public SpiTransport {
 public:
  static constexpr std::size_t kMaxFrames = 8;
  SpidevTransport() = default;
  SpidevTransport(const SpidevTransport&) = delete;
  SpidevTransport& operator=(const SpidevTransport&) = delete;

  // SPI mode 0..3, 8-bit words, `speed_hz`. Success on success, or a failure of one line why.
  Status open(const std::string& path, int mode, std::uint32_t speed_hz);
  bool transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t frame_bytes, std::size_t frames) noexcept override;
  int last_errno() const { return last_errno_; }

 private:
  UniqueFd fd_;
  std::uint32_t speed_hz_ = 0;
  int last_errno_ = 0;
};

}  // namespace orientd::io
