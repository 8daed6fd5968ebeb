// A CAN or CAN FD frame as plain data, and the can-utils text format ("123#DEADBEEF",
// "123##1DEADBEEF" for FD with flags nibble 1 = BRS) shared with cansend, candump -L and
// canplayer, used for logs, stdout output and test vectors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace orientd::io {

struct CanFrame {
  std::uint32_t id = 0;     // 11-bit (or 29-bit when extended)
  bool extended = false;
  bool fd = false;
  std::uint8_t len = 0;     // 0..8 classic; 0..8, 12, 16, 20, 24, 32, 48, 64 FD
  std::array<std::uint8_t, 64> data{};
};

// Writes the text form into buf (no allocation; for real-time-adjacent code) and returns its
// length, or 0 when buf is too small (kMaxCanText is always enough).
inline constexpr std::size_t kMaxCanText = 8 + 3 + 128 + 1;
std::size_t format_can_text(const CanFrame& f, char* buf, std::size_t size);
std::string to_can_text(const CanFrame& f);

// Parses the text form; false (out untouched) for anything malformed: bad hex, wrong length
// for the kind, an identifier out of range.
bool parse_can_text(std::string_view text, CanFrame& out);

// A valid FD length ≥ n (n ≤ 64).
std::uint8_t fd_length_for(std::size_t n);

}  // namespace orientd::io
