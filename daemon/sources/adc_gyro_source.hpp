// io.gyro = "ads8688": on each trigger edge the acquisition thread reads the three rate-sensor
// channels from the ADC (three 32-bit SPI frames, about 10 µs at 10 MHz). The sample is stamped
// with when the ADC converted it, not with the edge: the conversions happen when the SPI message
// goes out, one wake-up latency after the edge (io/ads8688.hpp `sample_time_ns`, the timing model
// in docs/adc-ads8688.md). A failed transfer is a counted read failure, never a wait.
#pragma once

#include "config/orientd_config.hpp"
#include "daemon/rt/clock.hpp"
#include "daemon/sources/sources.hpp"
#include "io/ads8688.hpp"

namespace orientd {

class AdcGyroSource final : public GyroSource {
 public:
  using Clock = Timestamp (*)();  // CLOCK_MONOTONIC; a test gives the device model's clock
  AdcGyroSource(io::Ads8688& adc, std::uint32_t speed_hz, Clock clock = &monotonic_now)
      : adc_(adc), speed_hz_(speed_hz), clock_(clock) {}
  bool read(Timestamp /*edge_time*/, GyroSample& out) override {
    const Timestamp before = clock_();
    const bool ok = adc_.read(out.u);
    const Timestamp after = clock_();
    out.t = Timestamp::from_ns(io::ads8688::sample_time_ns(before.ns(), after.ns(), speed_hz_));
    return ok;
  }

 private:
  io::Ads8688& adc_;
  std::uint32_t speed_hz_;
  Clock clock_;
};

constexpr io::Ads8688Range to_ads8688(AdcRange r) {
  switch (r) {
    case AdcRange::kBipolar10V24: return io::Ads8688Range::kBipolar10V24;
    case AdcRange::kBipolar5V12: return io::Ads8688Range::kBipolar5V12;
    case AdcRange::kBipolar2V56: return io::Ads8688Range::kBipolar2V56;
    case AdcRange::kUnipolar10V24: return io::Ads8688Range::kUnipolar10V24;
    case AdcRange::kUnipolar5V12: return io::Ads8688Range::kUnipolar5V12;
  }
  return io::Ads8688Range::kUnipolar5V12;
}

}  // namespace orientd
