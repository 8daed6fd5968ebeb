#include "io/tracker_protocol.hpp"

#include <cmath>
#include <cstring>

#include "io/crc16.hpp"

namespace orientd::io {
namespace {

void put_le(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get_le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

// Payload offsets.
constexpr std::size_t kType = 0, kId = 1, kSeq = 2, kStatus = 3, kTime = 4, kQuat = 12, kStars = 28, kReserved = 29;

}  // namespace

void encode_tracker_frame(const TrackerMessage& m, std::uint8_t* out) {
  out[0] = kTrackerSync0;
  out[1] = kTrackerSync1;
  out[2] = static_cast<std::uint8_t>(kTrackerPayloadBytes);
  std::uint8_t* p = out + 3;
  std::memset(p, 0, kTrackerPayloadBytes);
  p[kType] = kTrackerMsgAttitude;
  p[kId] = m.tracker_id;
  p[kSeq] = m.sequence;
  p[kStatus] = m.status;
  put_le(p + kTime, m.t_exposure_tracker_ns, 8);
  for (int i = 0; i < 4; ++i) {
    const double scaled = std::nearbyint(m.q[static_cast<std::size_t>(i)] / kTrackerQuatLsb);
    const double clamped = scaled < -2147483648.0 ? -2147483648.0 : scaled > 2147483647.0 ? 2147483647.0 : scaled;
    const auto v = static_cast<std::int32_t>(clamped);
    put_le(p + kQuat + 4 * i, static_cast<std::uint32_t>(v), 4);
  }
  p[kStars] = m.stars;
  const std::uint16_t crc = crc16_ccitt(out + 2, 1 + kTrackerPayloadBytes);
  out[3 + kTrackerPayloadBytes] = static_cast<std::uint8_t>(crc & 0xFF);
  out[4 + kTrackerPayloadBytes] = static_cast<std::uint8_t>(crc >> 8);
}

void TrackerStreamParser::resync(std::size_t n) noexcept {
  // Skip at least `n` bytes, then keep what may start the next frame: A5 5A ..., or a lone
  // trailing A5.
  std::size_t start = n;
  while (start < size_) {
    if (buf_[start] == kTrackerSync0 && (start + 1 == size_ || buf_[start + 1] == kTrackerSync1)) break;
    ++start;
  }
  c_.skipped_bytes += start;
  std::memmove(buf_.data(), buf_.data() + start, size_ - start);
  size_ -= start;
  // What is kept may itself be a bad header (e.g. A5 5A followed by a wrong length).
  if (size_ >= 3 && buf_[2] != kTrackerPayloadBytes) {
    ++c_.bad_length;
    resync(1);
  }
}

bool TrackerStreamParser::complete(TrackerMessage& out) noexcept {
  const std::uint16_t want = crc16_ccitt(buf_.data() + 2, 1 + kTrackerPayloadBytes);
  const std::uint16_t got = static_cast<std::uint16_t>(buf_[3 + kTrackerPayloadBytes] | (buf_[4 + kTrackerPayloadBytes] << 8));
  if (want != got) {
    ++c_.bad_crc;
    resync(1);  // a false sync inside noise: the real frame may start later in the buffer
    return false;
  }
  const std::uint8_t* p = buf_.data() + 3;
  const bool reserved_zero = p[kReserved] == 0 && p[kReserved + 1] == 0 && p[kReserved + 2] == 0;
  if (p[kType] != kTrackerMsgAttitude || (p[kId] != 1 && p[kId] != 2) || !reserved_zero) {
    ++c_.bad_content;
    size_ = 0;  // a whole, intact frame: nothing in it to rescan
    return false;
  }
  out.tracker_id = p[kId];
  out.sequence = p[kSeq];
  out.status = p[kStatus];
  out.t_exposure_tracker_ns = get_le(p + kTime, 8);
  for (int i = 0; i < 4; ++i)
    out.q[static_cast<std::size_t>(i)] =
        static_cast<double>(static_cast<std::int32_t>(static_cast<std::uint32_t>(get_le(p + kQuat + 4 * i, 4)))) * kTrackerQuatLsb;
  out.stars = p[kStars];
  size_ = 0;
  ++c_.frames;
  return true;
}

bool TrackerStreamParser::push(std::uint8_t byte, TrackerMessage& out) noexcept {
  buf_[size_++] = byte;
  if (size_ == 1 && byte != kTrackerSync0) return resync(1), false;
  if (size_ == 2 && byte != kTrackerSync1) return resync(1), false;
  if (size_ == 3 && byte != kTrackerPayloadBytes) {
    ++c_.bad_length;
    return resync(1), false;
  }
  if (size_ < kTrackerFrameBytes) return false;
  return complete(out);
}

}  // namespace orientd::io
