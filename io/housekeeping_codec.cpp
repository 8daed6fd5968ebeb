#include "io/housekeeping_codec.hpp"

#include "io/bit_field.hpp"
#include "io/block_set.hpp"

namespace orientd::io {
namespace {

using HkBlocks = Blocks<8>;
constexpr double kOffsetLsbArcsecS = 0.01, kLambdaLsbArcsec = 0.1;

unsigned sat(unsigned v, unsigned max) { return v > max ? max : v; }

HkBlocks make_blocks(const HousekeepingValues& v) {
  HkBlocks b{};
  put_bits(b[0].data(), 0, 8, v.health);
  put_bits(b[0].data(), 8, 8, v.mode);
  put_bits(b[0].data(), 16, 32, v.uptime_s);
  put_bits(b[0].data(), 48, 8, v.last_source);
  for (unsigned i = 0; i < 2; ++i) {
    put_bits(b[1].data(), 16 * i, 8, static_cast<std::uint8_t>(v.tracker_state[i]));
    put_bits(b[1].data(), 16 * i + 8, 8, v.tracker_age_ds[i]);
  }
  put_bits(b[1].data(), 32, 8, v.window);
  put_bits(b[1].data(), 40, 16, v.lambda_updates);
  put_bits(b[2].data(), 0, 16, v.missed_edges);
  put_bits(b[2].data(), 16, 16, v.deadline_misses);
  put_bits(b[2].data(), 32, 16, v.ring_drops);
  put_bits(b[2].data(), 48, 8, v.trigger_timeouts);
  put_bits(b[3].data(), 0, 16, v.tracker_frames_rejected);
  put_bits(b[3].data(), 16, 16, v.tracker_results_rejected);
  put_bits(b[3].data(), 32, 16, v.can_rx_rejected);
  put_bits(b[3].data(), 48, 8, v.can_tx_failures);
  for (std::size_t s = 0; s < 3; ++s) {
    const SensorCalibrationHk& c = v.sensor[s];
    std::uint8_t* blk = b[4 + s].data();
    put_bits(blk, 0, 24, to_signed_field(c.offset_arcsec_s / kOffsetLsbArcsecS, 24));
    put_bits(blk, 24, 20, to_signed_field(c.scale_ppm, 20));
    put_bits(blk, 44, 6, sat(c.offset_updates, 63));
    put_bits(blk, 50, 6, sat(c.scale_updates, 63));
  }
  for (unsigned a = 0; a < 3; ++a) put_bits(b[7].data(), 16 * a, 16, to_signed_field(v.lambda_rotvec_arcsec[a] / kLambdaLsbArcsec, 16));
  return b;
}

HousekeepingValues read_blocks(const HkBlocks& b) {
  HousekeepingValues v;
  v.health = static_cast<std::uint8_t>(get_bits(b[0].data(), 0, 8));
  v.mode = static_cast<std::uint8_t>(get_bits(b[0].data(), 8, 8));
  v.uptime_s = static_cast<std::uint32_t>(get_bits(b[0].data(), 16, 32));
  v.last_source = static_cast<std::uint8_t>(get_bits(b[0].data(), 48, 8));
  for (unsigned i = 0; i < 2; ++i) {
    v.tracker_state[i] = static_cast<TrackerState>(get_bits(b[1].data(), 16 * i, 8));
    v.tracker_age_ds[i] = static_cast<std::uint8_t>(get_bits(b[1].data(), 16 * i + 8, 8));
  }
  v.window = static_cast<std::uint8_t>(get_bits(b[1].data(), 32, 8));
  v.lambda_updates = static_cast<std::uint16_t>(get_bits(b[1].data(), 40, 16));
  v.missed_edges = static_cast<std::uint16_t>(get_bits(b[2].data(), 0, 16));
  v.deadline_misses = static_cast<std::uint16_t>(get_bits(b[2].data(), 16, 16));
  v.ring_drops = static_cast<std::uint16_t>(get_bits(b[2].data(), 32, 16));
  v.trigger_timeouts = static_cast<std::uint8_t>(get_bits(b[2].data(), 48, 8));
  v.tracker_frames_rejected = static_cast<std::uint16_t>(get_bits(b[3].data(), 0, 16));
  v.tracker_results_rejected = static_cast<std::uint16_t>(get_bits(b[3].data(), 16, 16));
  v.can_rx_rejected = static_cast<std::uint16_t>(get_bits(b[3].data(), 32, 16));
  v.can_tx_failures = static_cast<std::uint8_t>(get_bits(b[3].data(), 48, 8));
  for (std::size_t s = 0; s < 3; ++s) {
    const std::uint8_t* blk = b[4 + s].data();
    SensorCalibrationHk& c = v.sensor[s];
    c.offset_arcsec_s = static_cast<double>(sign_extend(get_bits(blk, 0, 24), 24)) * kOffsetLsbArcsecS;
    c.scale_ppm = static_cast<double>(sign_extend(get_bits(blk, 24, 20), 20));
    c.offset_updates = static_cast<unsigned>(get_bits(blk, 44, 6));
    c.scale_updates = static_cast<unsigned>(get_bits(blk, 50, 6));
  }
  for (unsigned a = 0; a < 3; ++a)
    v.lambda_rotvec_arcsec[a] = static_cast<double>(sign_extend(get_bits(b[7].data(), 16 * a, 16), 16)) * kLambdaLsbArcsec;
  return v;
}

}  // namespace

HousekeepingFrames encode_housekeeping(const HousekeepingValues& v, std::uint8_t counter, std::uint32_t base_id, bool fd) noexcept {
  HousekeepingFrames out;
  out.count = frame_block_set(make_blocks(v), counter, base_id, fd, out.frames.data());
  return out;
}

std::optional<DecodedHousekeeping> decode_housekeeping(std::span<const CanFrame> frames, std::uint32_t base_id, bool fd) noexcept {
  HkBlocks b{};
  DecodedHousekeeping d;
  if (!unframe_block_set(frames, base_id, fd, b, d.counter)) return std::nullopt;
  d.values = read_blocks(b);
  if (static_cast<unsigned>(d.values.tracker_state[0]) > 3 || static_cast<unsigned>(d.values.tracker_state[1]) > 3) return std::nullopt;
  return d;
}

}  // namespace orientd::io
