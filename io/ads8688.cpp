#include "io/ads8688.hpp"

#include <cstdio>

namespace orientd::io {

double ads8688::code_to_mv(std::uint16_t code, Ads8688Range r) {
  constexpr double kVrefMv = 4096.0;
  switch (r) {
    case Ads8688Range::kBipolar10V24: return (static_cast<double>(code) - 32768.0) * (2.5 * kVrefMv / 32768.0);
    case Ads8688Range::kBipolar5V12: return (static_cast<double>(code) - 32768.0) * (1.25 * kVrefMv / 32768.0);
    case Ads8688Range::kBipolar2V56: return (static_cast<double>(code) - 32768.0) * (0.625 * kVrefMv / 32768.0);
    case Ads8688Range::kUnipolar10V24: return static_cast<double>(code) * (2.5 * kVrefMv / 65536.0);
    case Ads8688Range::kUnipolar5V12: return static_cast<double>(code) * (1.25 * kVrefMv / 65536.0);
  }
  return 0.0;
}

bool Ads8688::frames(const std::uint16_t* commands, std::uint16_t* results, std::size_t n) noexcept {
  std::uint8_t tx[4 * SpidevTransport::kMaxFrames] = {}, rx[4 * SpidevTransport::kMaxFrames] = {};
  if (n > SpidevTransport::kMaxFrames) return false;
  for (std::size_t i = 0; i < n; ++i) {
    tx[4 * i] = static_cast<std::uint8_t>(commands[i] >> 8);  // MSB first
    tx[4 * i + 1] = static_cast<std::uint8_t>(commands[i]);
  }
  if (!spi_.transfer(tx, rx, 4, n)) return false;
  for (std::size_t i = 0; i < n; ++i) results[i] = static_cast<std::uint16_t>(rx[4 * i + 2] << 8 | rx[4 * i + 3]);
  return true;
}

Status Ads8688::init(Ads8688Range range) {
  range_ = range;
  std::uint16_t cmd[kChannels + 1], res[kChannels + 1];
  cmd[0] = ads8688::kReset;
  if (!frames(cmd, res, 1)) return Status::failure("ADS8688: SPI transfer failed (reset)");
  for (int ch = 0; ch < kChannels; ++ch) cmd[ch] = ads8688::write_register(ads8688::range_register(ch), static_cast<std::uint8_t>(range));
  if (!frames(cmd, res, kChannels)) return Status::failure("ADS8688: SPI transfer failed (range registers)");
  for (int ch = 0; ch < kChannels; ++ch) {
    cmd[0] = ads8688::read_register(ads8688::range_register(ch));
    if (!frames(cmd, res, 1)) return Status::failure("ADS8688: SPI transfer failed (read-back)");
    const auto got = static_cast<std::uint8_t>(res[0] >> 8);
    if (got != static_cast<std::uint8_t>(range)) {
      char b[160];
      std::snprintf(b, sizeof b, "ADS8688: channel %d range register reads back 0x%02X instead of 0x%02X (no device, or wrong SPI mode or wiring)",
                    ch, got, static_cast<unsigned>(range));
      return Status::failure(b);
    }
  }
  // Select channel 0 for the first frame of the first read().
  cmd[0] = ads8688::man_channel(0);
  if (!frames(cmd, res, 1)) return Status::failure("ADS8688: SPI transfer failed (channel select)");
  return {};
}

bool Ads8688::read(std::array<double, 3>& mv) noexcept {
  // Frame k converts channel k (selected by the frame before) and selects channel k + 1; the last
  // selects channel 0 again for the next sample.
  const std::uint16_t cmd[kChannels] = {ads8688::man_channel(1), ads8688::man_channel(2), ads8688::man_channel(0)};
  std::uint16_t res[kChannels];
  if (!frames(cmd, res, kChannels)) return false;
  for (int ch = 0; ch < kChannels; ++ch) mv[static_cast<std::size_t>(ch)] = ads8688::code_to_mv(res[ch], range_);
  return true;
}

}  // namespace orientd::io
