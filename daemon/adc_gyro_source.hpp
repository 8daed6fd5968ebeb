// io.gyro = "ads8688": on each trigger edge the acquisition thread reads the three rate-sensor
// channels from the ADC (three 32-bit SPI frames, about 10 µs at 10 MHz) and stamps them with the
// edge's time. A failed transfer is a counted read failure, never a wait.
#pragma once

#include "config/orientd_config.hpp"
#include "daemon/sources.hpp"
#include "io/ads8688.hpp"

namespace orientd {

class AdcGyroSource final : public GyroSource {
 public:
  explicit AdcGyroSource(io::Ads8688& adc) : adc_(adc) {}
  bool read(Timestamp edge_time, GyroSample& out) override {
    out.t = edge_time;
    return adc_.read(out.u);
  }

 private:
  io::Ads8688& adc_;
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
