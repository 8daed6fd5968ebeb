#include "io/tracker_can.hpp"

#include <cstring>

#include "io/bit_field.hpp"
#include "io/crc16.hpp"

namespace orientd::io {
namespace {

constexpr std::uint64_t kTimeMask = (std::uint64_t{1} << kTrackerCanTimeBits) - 1;

// CRC over the counter, bytes 1..7 of frames +0..+2 and bytes 1..5 of +3.
std::uint16_t set_crc(const std::array<std::array<std::uint8_t, 8>, kTrackerCanFrames>& d) {
  std::uint16_t c = crc16_ccitt(&d[0][0], 1);
  for (std::size_t i = 0; i < 3; ++i) c = crc16_ccitt(&d[i][1], 7, c);
  return crc16_ccitt(&d[3][1], 5, c);
}

}  // namespace

std::array<CanFrame, kTrackerCanFrames> encode_tracker_can(const TrackerMessage& m, std::uint32_t base_id) noexcept {
  std::array<std::array<std::uint8_t, 8>, kTrackerCanFrames> d{};
  for (auto& f : d) f[0] = m.sequence;
  put_bits(&d[0][1], 0, 56, m.t_exposure_tracker_ns & kTimeMask);
  for (std::size_t i = 0; i < 4; ++i)
    put_bits(&d[1 + i / 2][1], 28 * static_cast<unsigned>(i % 2), 28, to_signed_field(m.q[i] / kTrackerCanQuatLsb, 28));
  d[3][1] = m.status;
  d[3][2] = m.stars;
  d[3][3] = m.tracker_id;
  const std::uint16_t crc = set_crc(d);
  d[3][6] = static_cast<std::uint8_t>(crc & 0xFF);
  d[3][7] = static_cast<std::uint8_t>(crc >> 8);
  std::array<CanFrame, kTrackerCanFrames> out{};
  for (std::size_t i = 0; i < kTrackerCanFrames; ++i) {
    out[i].id = base_id + static_cast<std::uint32_t>(i);
    out[i].len = 8;
    std::memcpy(out[i].data.data(), d[i].data(), 8);
  }
  return out;
}

bool TrackerCanAssembler::push(const CanFrame& f, TrackerMessage& out) noexcept {
  if (f.extended || !owns(f.id)) return false;
  ++c_.frames;
  if (f.fd || f.len != 8) {
    ++c_.bad_length;
    return false;
  }
  const unsigned slot = f.id - base_;
  const unsigned bit = 1u << slot;
  // A frame of another set, or one this set already has, ends the set being collected.
  if (have_ != 0 && (f.data[0] != counter_ || (have_ & bit) != 0)) {
    ++c_.incomplete;
    have_ = 0;
  }
  counter_ = f.data[0];
  have_ |= bit;
  std::memcpy(data_[slot].data(), f.data.data(), 8);
  if (have_ != (1u << kTrackerCanFrames) - 1) return false;
  have_ = 0;
  return complete(out);
}

bool TrackerCanAssembler::complete(TrackerMessage& out) noexcept {
  const auto& d3 = data_[3];
  if (set_crc(data_) != static_cast<std::uint16_t>(d3[6] | (d3[7] << 8))) {
    ++c_.bad_crc;
    return false;
  }
  if ((d3[3] != 1 && d3[3] != 2) || d3[4] != 0 || d3[5] != 0) {
    ++c_.bad_content;
    return false;
  }
  TrackerMessage m;
  m.sequence = counter_;
  m.t_exposure_tracker_ns = get_bits(&data_[0][1], 0, 56);
  for (std::size_t i = 0; i < 4; ++i)
    m.q[i] = static_cast<double>(sign_extend(get_bits(&data_[1 + i / 2][1], 28 * static_cast<unsigned>(i % 2), 28), 28)) *
             kTrackerCanQuatLsb;
  m.status = d3[1];
  m.stars = d3[2];
  m.tracker_id = d3[3];
  out = m;
  ++c_.results;
  return true;
}

}  // namespace orientd::io
