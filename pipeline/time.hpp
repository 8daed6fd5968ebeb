// Typed time for the whole pipeline: one monotonic timeline in integer nanoseconds.
//
// Every sample carries a Timestamp on the daemon's monotonic timeline (CLOCK_MONOTONIC live,
// the recording's own timeline in replay). Durations are differences of Timestamps. There are no
// raw integers or doubles of time across interfaces: conversions to seconds happen only where a
// formula needs them (`to_seconds`), and are named so.
#pragma once

#include <compare>
#include <cstdint>

namespace orientd {

class Duration {
 public:
  constexpr Duration() = default;
  static constexpr Duration from_ns(std::int64_t ns) { return Duration{ns}; }
  static constexpr Duration from_us(std::int64_t us) { return Duration{us * 1000}; }
  static constexpr Duration from_ms(std::int64_t ms) { return Duration{ms * 1000000}; }
  static constexpr Duration from_s(std::int64_t s) { return Duration{s * 1000000000}; }
  // Rounds to the nearest nanosecond; for config values given in seconds.
  static constexpr Duration from_seconds(double s) {
    const double ns = s * 1e9;
    return Duration{static_cast<std::int64_t>(ns < 0 ? ns - 0.5 : ns + 0.5)};
  }
  constexpr std::int64_t ns() const { return ns_; }
  constexpr double to_seconds() const { return static_cast<double>(ns_) * 1e-9; }

  constexpr auto operator<=>(const Duration&) const = default;
  constexpr Duration operator+(Duration o) const { return Duration{ns_ + o.ns_}; }
  constexpr Duration operator-(Duration o) const { return Duration{ns_ - o.ns_}; }
  constexpr Duration operator-() const { return Duration{-ns_}; }
  constexpr Duration operator*(std::int64_t k) const { return Duration{ns_ * k}; }
  constexpr Duration operator/(std::int64_t k) const { return Duration{ns_ / k}; }
  constexpr Duration& operator+=(Duration o) { ns_ += o.ns_; return *this; }
  constexpr Duration& operator-=(Duration o) { ns_ -= o.ns_; return *this; }
  constexpr Duration abs() const { return Duration{ns_ < 0 ? -ns_ : ns_}; }

 private:
  constexpr explicit Duration(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

class Timestamp {
 public:
  constexpr Timestamp() = default;
  static constexpr Timestamp from_ns(std::int64_t ns) { return Timestamp{ns}; }
  constexpr std::int64_t ns() const { return ns_; }
  constexpr double to_seconds() const { return static_cast<double>(ns_) * 1e-9; }

  constexpr auto operator<=>(const Timestamp&) const = default;
  constexpr Timestamp operator+(Duration d) const { return Timestamp{ns_ + d.ns()}; }
  constexpr Timestamp operator-(Duration d) const { return Timestamp{ns_ - d.ns()}; }
  constexpr Duration operator-(Timestamp o) const { return Duration::from_ns(ns_ - o.ns_); }
  constexpr Timestamp& operator+=(Duration d) { ns_ += d.ns(); return *this; }

 private:
  constexpr explicit Timestamp(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

}  // namespace orientd
