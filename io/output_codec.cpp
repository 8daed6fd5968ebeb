#include "io/output_codec.hpp"

#include <cmath>
#include <cstring>

#include "io/crc16.hpp"

namespace orientd::io {
namespace {

constexpr std::size_t kBlocks = 5;      // the five 7-byte signal blocks
constexpr std::size_t kBlockBytes = 7;
using Blocks = std::array<std::array<std::uint8_t, kBlockBytes>, kBlocks>;

// Little-endian bit field of `bits` starting at bit `start` of a 7-byte block (bit 0 = LSB of
// byte 0): the DBC's Intel order with the block at frame byte 1.
void put_bits(std::array<std::uint8_t, kBlockBytes>& b, unsigned start, unsigned bits, std::uint64_t v) {
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned bit = start + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((v >> i) & 1u) b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] | mask);
    else b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] & ~mask);
  }
}
std::uint64_t get_bits(const std::array<std::uint8_t, kBlockBytes>& b, unsigned start, unsigned bits) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < bits; ++i) {
    const unsigned bit = start + i;
    if ((b[bit / 8] >> (bit % 8)) & 1u) v |= std::uint64_t{1} << i;
  }
  return v;
}
std::int64_t sign_extend(std::uint64_t v, unsigned bits) {
  const std::uint64_t m = std::uint64_t{1} << (bits - 1);
  return static_cast<std::int64_t>((v ^ m) - m);
}

// Rounds and saturates to a signed field of `bits`; NaN becomes 0 (the codec must not trap).
std::uint64_t to_signed_field(double x, unsigned bits) {
  const double hi = std::ldexp(1.0, static_cast<int>(bits) - 1) - 1.0;
  double r = std::isfinite(x) ? std::round(x) : 0.0;
  if (r > hi) r = hi;
  if (r < -hi - 1.0) r = -hi - 1.0;
  const auto s = static_cast<std::int64_t>(r);
  return static_cast<std::uint64_t>(s) & ((std::uint64_t{1} << bits) - 1);
}

std::uint8_t clamp_u8(std::int64_t v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); }

Blocks make_blocks(const EstimatorOutput& o) {
  Blocks b{};
  const std::int64_t t_us = o.t.ns() >= 0 ? o.t.ns() / 1000 : 0;  // the timeline starts at 0
  put_bits(b[0], 0, 56, static_cast<std::uint64_t>(t_us) & ((std::uint64_t{1} << 56) - 1));
  const Quat& q = o.q_inertial_from_body;
  put_bits(b[1], 0, 28, to_signed_field(q.w() / kOutputQuatLsb, 28));
  put_bits(b[1], 28, 28, to_signed_field(q.x() / kOutputQuatLsb, 28));
  put_bits(b[2], 0, 28, to_signed_field(q.y() / kOutputQuatLsb, 28));
  put_bits(b[2], 28, 28, to_signed_field(q.z() / kOutputQuatLsb, 28));
  const Vec3 w = o.omega_body_rad_s / kRadPerArcsec / kOutputRateLsbArcsecS;
  put_bits(b[3], 0, 28, to_signed_field(w.x(), 28));
  put_bits(b[3], 28, 28, to_signed_field(w.y(), 28));
  put_bits(b[4], 0, 28, to_signed_field(w.z(), 28));
  put_bits(b[4], 28, 4, static_cast<std::uint64_t>(o.source) & 0xFu);
  put_bits(b[4], 32, 8, clamp_u8(o.window));
  put_bits(b[4], 40, 8, o.flags & 0xFFu);
  put_bits(b[4], 48, 8, clamp_u8(o.epoch_age.ns() / 100000000));
  return b;
}

std::uint16_t set_crc(std::uint8_t counter, const Blocks& b) {
  std::uint16_t c = crc16_ccitt(&counter, 1);
  for (const auto& blk : b) c = crc16_ccitt(blk.data(), kBlockBytes, c);
  return c;
}

}  // namespace

OutputFrames encode_output(const EstimatorOutput& o, std::uint8_t counter, const OutputCodecConfig& cfg) {
  const Blocks b = make_blocks(o);
  const std::uint16_t crc = set_crc(counter, b);
  OutputFrames out;
  if (cfg.fd) {
    CanFrame& f = out.frames[0];
    f.id = cfg.base_id;
    f.fd = true;
    f.len = 48;
    f.data[0] = counter;
    for (std::size_t i = 0; i < kBlocks; ++i) std::memcpy(&f.data[1 + kBlockBytes * i], b[i].data(), kBlockBytes);
    f.data[36] = static_cast<std::uint8_t>(crc & 0xFF);
    f.data[37] = static_cast<std::uint8_t>(crc >> 8);
    out.count = 1;
    return out;
  }
  for (std::size_t i = 0; i < kOutputClassicFrames; ++i) {
    CanFrame& f = out.frames[i];
    f.id = cfg.base_id + static_cast<std::uint32_t>(i);
    f.len = 8;
    f.data[0] = counter;
    if (i < kBlocks) std::memcpy(&f.data[1], b[i].data(), kBlockBytes);
  }
  out.frames[5].data[1] = static_cast<std::uint8_t>(crc & 0xFF);
  out.frames[5].data[2] = static_cast<std::uint8_t>(crc >> 8);
  out.count = kOutputClassicFrames;
  return out;
}

std::optional<DecodedOutput> decode_output(std::span<const CanFrame> frames, const OutputCodecConfig& cfg) {
  Blocks b{};
  std::uint8_t counter = 0;
  std::uint16_t crc = 0;
  if (cfg.fd) {
    if (frames.size() != 1) return std::nullopt;
    const CanFrame& f = frames[0];
    if (!f.fd || f.extended || f.id != cfg.base_id || f.len != 48) return std::nullopt;
    counter = f.data[0];
    for (std::size_t i = 0; i < kBlocks; ++i) std::memcpy(b[i].data(), &f.data[1 + kBlockBytes * i], kBlockBytes);
    crc = static_cast<std::uint16_t>(f.data[36] | (f.data[37] << 8));
    for (std::size_t i = 38; i < 48; ++i)
      if (f.data[i] != 0) return std::nullopt;  // reserved bytes are zero: anything else is not ours
  } else {
    if (frames.size() != kOutputClassicFrames) return std::nullopt;
    std::array<bool, kOutputClassicFrames> seen{};
    counter = frames[0].data[0];
    for (const CanFrame& f : frames) {
      if (f.fd || f.extended || f.len != 8 || f.id < cfg.base_id || f.id >= cfg.base_id + kOutputClassicFrames)
        return std::nullopt;
      const std::size_t i = f.id - cfg.base_id;
      if (seen[i] || f.data[0] != counter) return std::nullopt;
      seen[i] = true;
      if (i < kBlocks) std::memcpy(b[i].data(), &f.data[1], kBlockBytes);
      else {
        crc = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
        for (std::size_t k = 3; k < 8; ++k)
          if (f.data[k] != 0) return std::nullopt;  // reserved bytes are zero
      }
    }
  }
  if (crc != set_crc(counter, b)) return std::nullopt;
  const std::uint64_t source = get_bits(b[4], 28, 4);
  if (source > 3) return std::nullopt;
  DecodedOutput d;
  d.counter = counter;
  EstimatorOutput& o = d.output;
  o.t = Timestamp::from_ns(static_cast<std::int64_t>(get_bits(b[0], 0, 56)) * 1000);
  auto sq = [&](std::size_t blk, unsigned start) { return static_cast<double>(sign_extend(get_bits(b[blk], start, 28), 28)); };
  o.q_inertial_from_body = Quat(sq(1, 0) * kOutputQuatLsb, sq(1, 28) * kOutputQuatLsb, sq(2, 0) * kOutputQuatLsb,
                                sq(2, 28) * kOutputQuatLsb);
  const double k = kOutputRateLsbArcsecS * kRadPerArcsec;
  o.omega_body_rad_s = Vec3(sq(3, 0) * k, sq(3, 28) * k, sq(4, 0) * k);
  o.source = static_cast<OutputSource>(source);
  o.window = static_cast<int>(get_bits(b[4], 32, 8));
  o.flags = static_cast<std::uint32_t>(get_bits(b[4], 40, 8));
  o.epoch_age = Duration::from_ms(100) * static_cast<std::int64_t>(get_bits(b[4], 48, 8));
  return d;
}

}  // namespace orientd::io
