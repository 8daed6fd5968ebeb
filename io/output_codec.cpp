#include "io/output_codec.hpp"

#include <cmath>
#include <cstring>

#include "io/crc16.hpp"

namespace orientd::io {
namespace {

using Pdu = std::array<std::uint8_t, kOutputPduBytes>;

void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
void put_i32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
std::int32_t get_i32(const std::uint8_t* p) {
  std::uint32_t u = 0;
  for (int i = 3; i >= 0; --i) u = (u << 8) | p[i];
  return static_cast<std::int32_t>(u);
}
// Rounds and saturates; NaN becomes 0 (the estimator never emits one; the codec must not trap).
std::int32_t to_i32(double x) {
  if (!std::isfinite(x)) return 0;
  const double r = std::round(x);
  if (r >= 2147483647.0) return 2147483647;
  if (r <= -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(r);
}

std::uint16_t pdu_crc(std::uint8_t counter, const Pdu& pdu) {
  const std::uint16_t c = crc16_ccitt(&counter, 1);
  return crc16_ccitt(pdu.data(), kOutputPduBytes - 2, c);
}

Pdu make_pdu(const EstimatorOutput& o, std::uint8_t counter) {
  Pdu p{};
  put_u64(&p[0], static_cast<std::uint64_t>(o.t.ns()));
  const Quat& q = o.q_inertial_from_body;
  const double qs[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 4; ++i) put_i32(&p[8 + 4 * i], to_i32(qs[i] * kOutputQuatScale));
  for (int i = 0; i < 3; ++i)
    put_i32(&p[24 + 4 * i], to_i32(o.omega_body_rad_s[i] / kRadPerArcsec / kOutputRateLsbArcsecS));
  p[36] = static_cast<std::uint8_t>(o.source);
  p[37] = static_cast<std::uint8_t>(o.window < 0 ? 0 : o.window > 255 ? 255 : o.window);
  p[38] = static_cast<std::uint8_t>(o.flags & 0xFFu);
  const std::int64_t age_ds = o.epoch_age.ns() / 100000000;
  p[39] = static_cast<std::uint8_t>(age_ds < 0 ? 0 : age_ds > 255 ? 255 : age_ds);
  const std::uint16_t crc = pdu_crc(counter, p);
  p[40] = static_cast<std::uint8_t>(crc >> 8);
  p[41] = static_cast<std::uint8_t>(crc & 0xFF);
  return p;
}

}  // namespace

OutputFrames encode_output(const EstimatorOutput& o, std::uint8_t counter, const OutputCodecConfig& cfg) {
  const Pdu p = make_pdu(o, counter);
  OutputFrames out;
  if (cfg.fd) {
    CanFrame& f = out.frames[0];
    f.id = cfg.base_id;
    f.fd = true;
    f.len = 48;
    f.data[0] = counter;
    std::memcpy(&f.data[1], p.data(), kOutputPduBytes);
    out.count = 1;
    return out;
  }
  for (std::size_t i = 0; i < kOutputClassicFrames; ++i) {
    CanFrame& f = out.frames[i];
    f.id = cfg.base_id + static_cast<std::uint32_t>(i);
    f.len = 8;
    f.data[0] = counter;
    std::memcpy(&f.data[1], &p[7 * i], 7);
  }
  out.count = kOutputClassicFrames;
  return out;
}

std::optional<DecodedOutput> decode_output(std::span<const CanFrame> frames, const OutputCodecConfig& cfg) {
  Pdu p{};
  std::uint8_t counter = 0;
  if (cfg.fd) {
    if (frames.size() != 1) return std::nullopt;
    const CanFrame& f = frames[0];
    if (!f.fd || f.id != cfg.base_id || f.len != 48) return std::nullopt;
    counter = f.data[0];
    std::memcpy(p.data(), &f.data[1], kOutputPduBytes);
  } else {
    if (frames.size() != kOutputClassicFrames) return std::nullopt;
    std::array<bool, kOutputClassicFrames> seen{};
    for (const CanFrame& f : frames) {
      if (f.fd || f.extended || f.len != 8 || f.id < cfg.base_id || f.id >= cfg.base_id + kOutputClassicFrames)
        return std::nullopt;
      const std::size_t i = f.id - cfg.base_id;
      if (seen[i]) return std::nullopt;
      if (i != 0 && f.data[0] != frames[0].data[0]) return std::nullopt;
      seen[i] = true;
      std::memcpy(&p[7 * i], &f.data[1], 7);
    }
    counter = frames[0].data[0];
  }
  const std::uint16_t crc = static_cast<std::uint16_t>((p[40] << 8) | p[41]);
  if (crc != pdu_crc(counter, p)) return std::nullopt;
  if (p[36] > 3) return std::nullopt;
  DecodedOutput d;
  d.counter = counter;
  EstimatorOutput& o = d.output;
  o.t = Timestamp::from_ns(static_cast<std::int64_t>(get_u64(&p[0])));
  o.q_inertial_from_body = Quat(get_i32(&p[8]) / kOutputQuatScale, get_i32(&p[12]) / kOutputQuatScale,
                                get_i32(&p[16]) / kOutputQuatScale, get_i32(&p[20]) / kOutputQuatScale);
  for (int i = 0; i < 3; ++i) o.omega_body_rad_s[i] = get_i32(&p[24 + 4 * i]) * kOutputRateLsbArcsecS * kRadPerArcsec;
  o.source = static_cast<OutputSource>(p[36]);
  o.window = p[37];
  o.flags = p[38];
  o.epoch_age = Duration::from_ms(100) * p[39];
  return d;
}

}  // namespace orientd::io
