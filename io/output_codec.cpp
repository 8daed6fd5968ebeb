#include "io/output_codec.hpp"

#include <cmath>
#include <limits>

#include "io/bit_field.hpp"
#include "io/block_set.hpp"

namespace orientd::io {
namespace {

using OutputBlocks = Blocks<6>;  // the six 7-byte signal blocks

std::uint8_t clamp_u8(std::int64_t v) { return static_cast<std::uint8_t>(v < 0 ? 0 : v > 255 ? 255 : v); }

// A 1σ in arcsec (or arcsec/s) as its 9-bit field: 0 only when none is stated (zero or negative),
// otherwise at least 1 count, so a stated figure below 0.05 does not read as "not stated"; a
// non-finite or huge figure saturates (the receiver reads "51.1 or more": do not trust it).
std::uint64_t sigma_field(double sigma_rad) {
  if (std::isnan(sigma_rad)) return kOutputSigmaMax;
  if (sigma_rad <= 0.0) return 0;
  const double counts = std::round(sigma_rad / kRadPerArcsec / kOutputSigmaLsb);
  return counts < 1.0 ? 1 : counts >= kOutputSigmaMax ? kOutputSigmaMax : static_cast<std::uint64_t>(counts);
}

OutputBlocks make_blocks(const EstimatorOutput& o) {
  OutputBlocks b{};
  const std::int64_t t_us = o.t.ns() >= 0 ? o.t.ns() / 1000 : 0;  // the timeline starts at 0
  put_bits(b[0].data(), 0, 56, static_cast<std::uint64_t>(t_us) & ((std::uint64_t{1} << 56) - 1));
  const Quat& q = o.q_inertial_from_body;
  put_bits(b[1].data(), 0, 28, to_signed_field(q.w() / kOutputQuatLsb, 28));
  put_bits(b[1].data(), 28, 28, to_signed_field(q.x() / kOutputQuatLsb, 28));
  put_bits(b[2].data(), 0, 28, to_signed_field(q.y() / kOutputQuatLsb, 28));
  put_bits(b[2].data(), 28, 28, to_signed_field(q.z() / kOutputQuatLsb, 28));
  const Vec3 w = o.omega_body_rad_s / kRadPerArcsec / kOutputRateLsbArcsecS;
  put_bits(b[3].data(), 0, 28, to_signed_field(w.x(), 28));
  put_bits(b[3].data(), 28, 28, to_signed_field(w.y(), 28));
  put_bits(b[4].data(), 0, 28, to_signed_field(w.z(), 28));
  put_bits(b[4].data(), 28, 4, static_cast<std::uint64_t>(o.source) & 0xFu);
  put_bits(b[4].data(), 32, 8, clamp_u8(o.window));
  put_bits(b[4].data(), 40, 8, o.flags & 0xFFu);
  put_bits(b[4].data(), 48, 8, clamp_u8(o.epoch_age.ns() / 100000000));
  for (int a = 0; a < 3; ++a) {
    put_bits(b[5].data(), 9 * a, 9, sigma_field(o.sigma_attitude_rad[a]));
    put_bits(b[5].data(), 27 + 9 * a, 9, sigma_field(o.sigma_rate_rad_s[a]));
  }
  return b;
}

}  // namespace

OutputFrames encode_output(const EstimatorOutput& o, std::uint8_t counter, const OutputCodecConfig& cfg) {
  OutputFrames out;
  out.count = frame_block_set(make_blocks(o), counter, cfg.base_id, cfg.fd, out.frames.data());
  return out;
}

std::optional<DecodedOutput> decode_output(std::span<const CanFrame> frames, const OutputCodecConfig& cfg) {
  OutputBlocks b{};
  std::uint8_t counter = 0;
  if (!unframe_block_set(frames, cfg.base_id, cfg.fd, b, counter)) return std::nullopt;
  const std::uint64_t source = get_bits(b[4].data(), 28, 4);
  if (source > 3 || get_bits(b[5].data(), 54, 2) != 0) return std::nullopt;
  DecodedOutput d;
  // The time tag is 56 bits of µs; in ns it must fit an int64 (up to 2^63 ns, 292 years): a
  // larger field is not a time this codec writes, and multiplying it would overflow.
  const std::uint64_t t_us = get_bits(b[0].data(), 0, 56);
  if (t_us > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 1000)) return std::nullopt;
  d.counter = counter;
  EstimatorOutput& o = d.output;
  o.t = Timestamp::from_ns(static_cast<std::int64_t>(t_us) * 1000);
  auto sq = [&](std::size_t blk, unsigned start) { return static_cast<double>(sign_extend(get_bits(b[blk].data(), start, 28), 28)); };
  o.q_inertial_from_body = Quat(sq(1, 0) * kOutputQuatLsb, sq(1, 28) * kOutputQuatLsb, sq(2, 0) * kOutputQuatLsb,
                                sq(2, 28) * kOutputQuatLsb);
  const double k = kOutputRateLsbArcsecS * kRadPerArcsec;
  o.omega_body_rad_s = Vec3(sq(3, 0) * k, sq(3, 28) * k, sq(4, 0) * k);
  o.source = static_cast<OutputSource>(source);
  o.window = static_cast<int>(get_bits(b[4].data(), 32, 8));
  o.flags = static_cast<std::uint32_t>(get_bits(b[4].data(), 40, 8));
  o.epoch_age = Duration::from_ms(100) * static_cast<std::int64_t>(get_bits(b[4].data(), 48, 8));
  const double s = kOutputSigmaLsb * kRadPerArcsec;
  for (int a = 0; a < 3; ++a) {
    o.sigma_attitude_rad[a] = static_cast<double>(get_bits(b[5].data(), 9 * a, 9)) * s;
    o.sigma_rate_rad_s[a] = static_cast<double>(get_bits(b[5].data(), 27 + 9 * a, 9)) * s;
  }
  return d;
}

}  // namespace orientd::io
