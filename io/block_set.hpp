// The framing shared by the daemon's own periodic sets (the 10 Hz output, the 1 Hz housekeeping):
// N signal blocks of 7 bytes, a set counter and a CRC-16/CCITT-FALSE over the counter and every
// block, so a receiver can tell a complete, consistent set from a mix of two.
//   classic CAN: N + 1 frames of 8 bytes at base .. base+N; byte 0 of each the counter, bytes
//     1..7 block i; the last frame carries the CRC in bytes 1..2, LSB first, and zeros after it.
//   CAN FD: one frame at base: byte 0 the counter, bytes 1..7N the blocks in order, then the CRC,
//     the rest zero, length the smallest FD length that holds it.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <span>

#include "io/can_frame.hpp"
#include "io/crc16.hpp"

namespace orientd::io {

inline constexpr std::size_t kBlockBytes = 7;
template <std::size_t N>
using Blocks = std::array<std::array<std::uint8_t, kBlockBytes>, N>;

template <std::size_t N>
std::uint16_t block_set_crc(std::uint8_t counter, const Blocks<N>& b) noexcept {
  std::uint16_t c = crc16_ccitt(&counter, 1);
  for (const auto& blk : b) c = crc16_ccitt(blk.data(), kBlockBytes, c);
  return c;
}

template <std::size_t N>
constexpr std::uint8_t block_set_fd_len() {
  constexpr std::size_t n = 1 + kBlockBytes * N + 2;
  static_assert(n <= 64, "an FD block set fits one frame");
  return n <= 8 ? 8 : n <= 12 ? 12 : n <= 16 ? 16 : n <= 20 ? 20 : n <= 24 ? 24 : n <= 32 ? 32 : n <= 48 ? 48 : 64;
}

// Writes the set into `out` (N + 1 frames classic, 1 FD); returns the number of frames.
template <std::size_t N>
std::size_t frame_block_set(const Blocks<N>& b, std::uint8_t counter, std::uint32_t base_id, bool fd, CanFrame* out) noexcept {
  const std::uint16_t crc = block_set_crc(counter, b);
  if (fd) {
    CanFrame& f = out[0];
    f = CanFrame{};
    f.id = base_id;
    f.fd = true;
    f.len = block_set_fd_len<N>();
    f.data[0] = counter;
    for (std::size_t i = 0; i < N; ++i) std::memcpy(&f.data[1 + kBlockBytes * i], b[i].data(), kBlockBytes);
    f.data[1 + kBlockBytes * N] = static_cast<std::uint8_t>(crc & 0xFF);
    f.data[2 + kBlockBytes * N] = static_cast<std::uint8_t>(crc >> 8);
    return 1;
  }
  for (std::size_t i = 0; i <= N; ++i) {
    CanFrame& f = out[i];
    f = CanFrame{};
    f.id = base_id + static_cast<std::uint32_t>(i);
    f.len = 8;
    f.data[0] = counter;
    if (i < N) std::memcpy(&f.data[1], b[i].data(), kBlockBytes);
  }
  out[N].data[1] = static_cast<std::uint8_t>(crc & 0xFF);
  out[N].data[2] = static_cast<std::uint8_t>(crc >> 8);
  return N + 1;
}

// Reads one complete set (classic frames in any order); false when an ID, a length, a counter,
// a reserved byte or the CRC is wrong.
template <std::size_t N>
bool unframe_block_set(std::span<const CanFrame> frames, std::uint32_t base_id, bool fd, Blocks<N>& b, std::uint8_t& counter) noexcept {
  std::uint16_t crc = 0;
  if (fd) {
    if (frames.size() != 1) return false;
    const CanFrame& f = frames[0];
    if (!f.fd || f.extended || f.id != base_id || f.len != block_set_fd_len<N>()) return false;
    counter = f.data[0];
    for (std::size_t i = 0; i < N; ++i) std::memcpy(b[i].data(), &f.data[1 + kBlockBytes * i], kBlockBytes);
    crc = static_cast<std::uint16_t>(f.data[1 + kBlockBytes * N] | (f.data[2 + kBlockBytes * N] << 8));
    for (std::size_t i = 3 + kBlockBytes * N; i < f.len; ++i)
      if (f.data[i] != 0) return false;  // reserved bytes are zero: anything else is not ours
  } else {
    if (frames.size() != N + 1) return false;
    std::array<bool, N + 1> seen{};
    counter = frames[0].data[0];
    for (const CanFrame& f : frames) {
      if (f.fd || f.extended || f.len != 8 || f.id < base_id || f.id > base_id + N) return false;
      const std::size_t i = f.id - base_id;
      if (seen[i] || f.data[0] != counter) return false;
      seen[i] = true;
      if (i < N) {
        std::memcpy(b[i].data(), &f.data[1], kBlockBytes);
      } else {
        crc = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
        for (std::size_t k = 3; k < 8; ++k)
          if (f.data[k] != 0) return false;
      }
    }
  }
  return crc == block_set_crc(counter, b);
}

}  // namespace orientd::io
