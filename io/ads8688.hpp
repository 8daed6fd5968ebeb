// TI ADS8688: 16-bit, 8-channel SAR ADC on SPI, here reading the three analog rate sensors.
// Framing (docs/adc-ads8688.md): 32-bit frames, SPI mode 1, chip select released between
// frames. SDI carries a 16-bit command in bits 31..16; SDO carries, in bits 15..0, the result of
// the conversion started at the beginning of the frame (the channel selected by the previous
// frame's manual-channel command). Commands: MAN_Ch_n = 0xC000 | n << 10 selects channel n for the
// next frame; program registers are written with (address << 9) | 0x100 | value and read with
// (address << 9), the value arriving in bits 15..8 of the same frame's SDO.
// Pure framing here; I/O through SpiTransport.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "io/spi_transport.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

enum class Ads8688Range : std::uint8_t {
  kBipolar10V24 = 0x00,   // ±2.5 × Vref (4.096 V)
  kBipolar5V12 = 0x01,    // ±1.25 × Vref
  kBipolar2V56 = 0x02,    // ±0.625 × Vref
  kUnipolar10V24 = 0x05,  // 0 .. 2.5 × Vref
  kUnipolar5V12 = 0x06,   // 0 .. 1.25 × Vref
};

namespace ads8688 {
constexpr std::uint16_t kNoOp = 0x0000;
constexpr std::uint16_t kReset = 0x8500;
constexpr std::uint16_t man_channel(int ch) { return static_cast<std::uint16_t>(0xC000 | (ch << 10)); }
constexpr std::uint16_t write_register(int addr, std::uint8_t v) { return static_cast<std::uint16_t>((addr << 9) | 0x100 | v); }
constexpr std::uint16_t read_register(int addr) { return static_cast<std::uint16_t>(addr << 9); }
constexpr int range_register(int ch) { return 0x05 + ch; }
// Code (straight binary) to millivolts for a range with Vref = 4.096 V.
double code_to_mv(std::uint16_t code, Ads8688Range r);

// The timing model of one sample (docs/adc-ads8688.md). The part has no conversion-start pin:
// each frame samples, as its chip select falls, the channel the previous frame selected, so the
// three channels are converted at the starts of the three frames of one SPI message, one frame
// period P apart, whenever the acquisition thread gets round to sending it after the trigger
// edge (its wake-up is tens of µs late at the median and milliseconds in the worst case). The
// thread reads the clock just before and just after the transfer; with the message taking
// [s, s + 3P] inside that window, the middle channel's conversion s + P is half a frame before
// the window's middle. The error is half the difference between the driver's set-up time before
// the first frame and its return time after the last, plus half any chip-select gap missing
// from P: microseconds, against the wake-up latency the edge's time would carry.
constexpr std::int64_t frame_ns(std::uint32_t speed_hz) { return (32 * 1000000000LL + speed_hz / 2) / speed_hz; }
constexpr std::int64_t sample_time_ns(std::int64_t before_ns, std::int64_t after_ns, std::uint32_t speed_hz) {
  return before_ns + (after_ns - before_ns) / 2 - frame_ns(speed_hz) / 2;
}
}  // namespace ads8688

class Ads8688 {
 public:
  static constexpr int kChannels = 3;  // the three rate sensors on channels 0, 1, 2

  explicit Ads8688(SpiTransport& spi) : spi_(spi) {}
  // Resets the device, sets every used channel's range and reads the ranges back (a wrong or
  // missing device fails here, at start-up). Primes the pipeline so read() starts at channel 0.
  Status init(Ads8688Range range);
  // One sample of the three channels, in mV, converted back to back. false on a transfer error.
  bool read(std::array<double, 3>& mv) noexcept;

 private:
  bool frames(const std::uint16_t* commands, std::uint16_t* results, std::size_t n) noexcept;
  SpiTransport& spi_;
  Ads8688Range range_ = Ads8688Range::kUnipolar5V12;
};

}  // namespace orientd::io
