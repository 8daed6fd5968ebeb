#include "io/can_frame.hpp"

#include <cstdio>
#include <initializer_list>

namespace orientd::io {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool valid_fd_length(std::size_t n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

}  // namespace

std::uint8_t fd_length_for(std::size_t n) {
  for (const std::uint8_t l : std::initializer_list<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64})
    if (l >= n) return l;
  return 64;
}

std::size_t format_can_text(const CanFrame& f, char* buf, std::size_t size) {
  if (size < kMaxCanText || f.len > 64) return 0;
  std::size_t n = 0;
  const int id_digits = f.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i) buf[n++] = kHex[(f.id >> (4 * i)) & 0xF];
  buf[n++] = '#';
  if (f.fd) {
    buf[n++] = '#';
    buf[n++] = '1';  // BRS: data phase at the higher bit rate
  }
  for (std::size_t i = 0; i < f.len; ++i) {
    buf[n++] = kHex[f.data[i] >> 4];
    buf[n++] = kHex[f.data[i] & 0xF];
  }
  buf[n] = '\0';
  return n;
}

std::string to_can_text(const CanFrame& f) {
  char buf[kMaxCanText];
  const std::size_t n = format_can_text(f, buf, sizeof buf);
  return std::string(buf, n);
}

bool parse_can_text(std::string_view s, CanFrame& out) {
  const auto hash = s.find('#');
  if (hash == std::string_view::npos || (hash != 3 && hash != 8)) return false;
  CanFrame f;
  f.extended = hash == 8;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(s[i]);
    if (v < 0) return false;
    f.id = (f.id << 4) | static_cast<std::uint32_t>(v);
  }
  if (f.extended ? f.id > 0x1FFFFFFFu : f.id > 0x7FFu) return false;
  std::string_view data = s.substr(hash + 1);
  if (!data.empty() && data[0] == '#') {
    if (data.size() < 2 || hex_value(data[1]) < 0) return false;
    f.fd = true;
    data = data.substr(2);
  }
  if (data.size() % 2 != 0) return false;
  const std::size_t n = data.size() / 2;
  if (f.fd ? !valid_fd_length(n) : n > 8) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = hex_value(data[2 * i]), lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.len = static_cast<std::uint8_t>(n);
  out = f;
  return true;
}

}  // namespace orientd::io
