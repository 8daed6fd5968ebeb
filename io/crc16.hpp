// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR):
// check value 0x29B1 for "123456789". Used by the CAN output set and the tracker protocols.
#pragma once

#include <cstddef>
#include <cstdint>

namespace orientd::io {

constexpr std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (data[i] << 8));
    for (int b = 0; b < 8; ++b)
      crc = static_cast<std::uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
  }
  return crc;
}

}  // namespace orientd::io
