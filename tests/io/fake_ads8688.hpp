// A model of the TI ADS8688 behind a fake SPI transport, for the driver's tests: 32-bit frames,
// command in the first half, the conversion of the previously selected channel (or a register's
// value) in the second; reset, range registers, manual channel selection; and when each
// conversion happened, on the model's own clock.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/ads8688.hpp"
#include "io/spi_transport.hpp"

namespace orientd::io {

class FakeAds8688 final : public SpiTransport {
 public:
  std::array<double, 8> input_mv{};  // what is on each channel's pin
  std::array<std::uint8_t, 0x40> reg{};
  std::vector<std::uint16_t> commands;  // every command word seen
  bool fail = false;
  bool absent = false;  // MISO floats high: every bit reads 1
  // Timing, on a clock of the model's own (ns): the driver's set-up before the first frame, the
  // chip-select gap after each frame, the return after the last; each frame lasts 32 SCLKs.
  static inline std::int64_t now_ns = 0;
  std::uint32_t speed_hz = 10000000;
  std::int64_t setup_ns = 0, gap_ns = 0, return_ns = 0;
  std::vector<std::int64_t> converted_at_ns[8];  // when each channel was sampled (chip select fell)

  bool transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t frame_bytes, std::size_t frames) noexcept override {
    if (fail || frame_bytes != 4) return false;
    now_ns += setup_ns;
    for (std::size_t f = 0; f < frames; ++f) {
      converted_at_ns[selected_].push_back(now_ns);
      now_ns += (32 * 1000000000LL) / speed_hz + (f + 1 < frames ? gap_ns : 0);
      const std::uint16_t cmd = static_cast<std::uint16_t>(tx[4 * f] << 8 | tx[4 * f + 1]);
      commands.push_back(cmd);
      std::uint16_t out = 0;
      const bool is_reg = (cmd & 0x8000) == 0 && cmd != 0;
      if (is_reg && (cmd & 0x100) == 0) out = static_cast<std::uint16_t>(reg[cmd >> 9] << 8);  // register read
      else out = convert(selected_);  // the conversion sampled as this frame began
      rx[4 * f] = rx[4 * f + 1] = 0;
      rx[4 * f + 2] = absent ? 0xFF : static_cast<std::uint8_t>(out >> 8);
      rx[4 * f + 3] = absent ? 0xFF : static_cast<std::uint8_t>(out);
      if (absent) rx[4 * f] = rx[4 * f + 1] = 0xFF;
      // The command takes effect at the end of the frame.
      if (cmd == ads8688::kReset) reg.fill(0), selected_ = 0;
      else if ((cmd & 0xC000) == 0xC000 && (cmd & 0x2000) == 0) selected_ = (cmd >> 10) & 7;
      else if (is_reg && (cmd & 0x100)) reg[cmd >> 9] = static_cast<std::uint8_t>(cmd);
    }
    now_ns += return_ns;
    return true;
  }

 private:
  std::uint16_t convert(int ch) const {
    const double v = input_mv[static_cast<std::size_t>(ch)];
    const std::uint8_t r = reg[static_cast<std::size_t>(ads8688::range_register(ch))];
    double code = 0;
    switch (r) {
      case 0x00: code = v / (2.5 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x01: code = v / (1.25 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x02: code = v / (0.625 * 4096.0 / 32768.0) + 32768.0; break;
      case 0x05: code = v / (2.5 * 4096.0 / 65536.0); break;
      case 0x06: code = v / (1.25 * 4096.0 / 65536.0); break;
      default: code = 0;
    }
    return static_cast<std::uint16_t>(std::clamp(std::floor(code), 0.0, 65535.0));
  }
  int selected_ = 0;
};

}  // namespace orientd::io
