// Little-endian bit fields in CAN payloads: bit 0 is the LSB of byte 0, a field of `bits` starting
// at bit `start` — the DBC's Intel byte order. Shared by every CAN codec so each describes its
// layout once, in DBC terms.
#pragma once

#include <cmath>
#include <cstdint>

namespace orientd::io {

inline void put_bits(std::uint8_t* b, unsigned start, unsigned bits, std::uint64_t v) noexcept {
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned bit = start + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((v >> i) & 1u) b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] | mask);
    else b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] & ~mask);
  }
}

inline std::uint64_t get_bits(const std::uint8_t* b, unsigned start, unsigned bits) noexcept {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned bit = start + i;
    if ((b[bit / 8] >> (bit % 8)) & 1u) v |= std::uint64_t{1} << i;
  }
  return v;
}

inline std::int64_t sign_extend(std::uint64_t v, unsigned bits) noexcept {
  const std::uint64_t m = std::uint64_t{1} << (bits - 1);
  return static_cast<std::int64_t>((v ^ m) - m);
}

// Rounds and saturates `x` to a signed field of `bits`; NaN becomes 0 (a codec must not trap).
inline std::uint64_t to_signed_field(double x, unsigned bits) noexcept {
  const double hi = std::ldexp(1.0, static_cast<int>(bits) - 1) - 1.0;
  double r = std::isfinite(x) ? std::round(x) : 0.0;
  if (r > hi) r = hi;
  if (r < -hi - 1.0) r = -hi - 1.0;
  const auto s = static_cast<std::int64_t>(r);
  return static_cast<std::uint64_t>(s) & ((std::uint64_t{1} << bits) - 1);
}

// Saturates to an unsigned field of `bits`; negative and NaN become 0.
inline std::uint64_t to_unsigned_field(double x, unsigned bits) noexcept {
  const double hi = std::ldexp(1.0, static_cast<int>(bits)) - 1.0;
  double r = std::isfinite(x) ? std::round(x) : 0.0;
  if (r > hi) r = hi;
  if (r < 0) r = 0;
  return static_cast<std::uint64_t>(r);
}

}  // namespace orientd::io
