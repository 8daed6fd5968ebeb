#include "io/command_codec.hpp"

#include "io/crc16.hpp"

namespace orientd::io {
namespace {

constexpr std::uint64_t kMod40 = std::uint64_t{1} << 40;

std::uint16_t crc_of(const CanFrame& f) { return crc16_ccitt(f.data.data(), 6); }

void seal(CanFrame& f) {
  const std::uint16_t c = crc_of(f);
  f.data[6] = static_cast<std::uint8_t>(c & 0xFF);
  f.data[7] = static_cast<std::uint8_t>(c >> 8);
}

std::int16_t i16_at(const CanFrame& f, std::size_t i) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(f.data[i] | (f.data[i + 1] << 8)));
}
void put_i16(CanFrame& f, std::size_t i, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  f.data[i] = static_cast<std::uint8_t>(u & 0xFF);
  f.data[i + 1] = static_cast<std::uint8_t>(u >> 8);
}

}  // namespace

DecodedInput decode_input(const CanFrame& f, const InputCodecConfig& cfg) noexcept {
  DecodedInput d;
  if (f.extended || f.fd || (f.id != cfg.command_id && f.id != cfg.time_sync_id)) return d;  // kOtherId
  if (f.len != 8) return d.verdict = InputVerdict::kBadLength, d;
  if (crc_of(f) != static_cast<std::uint16_t>(f.data[6] | (f.data[7] << 8))) return d.verdict = InputVerdict::kBadCrc, d;
  if (f.id == cfg.time_sync_id) {
    d.verdict = InputVerdict::kTimeSync;
    d.sync.counter = f.data[0];
    for (int i = 0; i < 5; ++i) d.sync.fc_time_us_mod |= static_cast<std::uint64_t>(f.data[1 + static_cast<std::size_t>(i)]) << (8 * i);
    return d;
  }
  d.command.counter = f.data[0];
  const std::uint8_t code = f.data[1];
  const bool arg_zero = f.data[2] == 0 && f.data[3] == 0 && f.data[4] == 0 && f.data[5] == 0;
  const bool hi_zero = f.data[4] == 0 && f.data[5] == 0;
  const bool mode_ok = f.data[2] < kTrackerModeCount && f.data[3] == 0 && hi_zero;
  if ((code == 0x01 && arg_zero) || code == 0x02 || (code == 0x03 && hi_zero) || (code == 0x04 && mode_ok)) {
    d.verdict = InputVerdict::kCommand;
    d.command.code = static_cast<CommandCode>(code);
    if (code == 0x02 || code == 0x03) d.command.arg = {i16_at(f, 2), i16_at(f, 4)};
    if (code == 0x04) d.command.mode = static_cast<TrackerMode>(f.data[2]);
    return d;
  }
  d.verdict = InputVerdict::kBadContent;
  return d;
}

CanFrame encode_command(const Command& c, const InputCodecConfig& cfg) noexcept {
  CanFrame f;
  f.id = cfg.command_id;
  f.len = 8;
  f.data[0] = c.counter;
  f.data[1] = static_cast<std::uint8_t>(c.code);
  // Only what the command carries; every other argument byte stays zero (checked on receipt).
  switch (c.code) {
    case CommandCode::kResetCalibration: break;
    case CommandCode::kLambdaXY: put_i16(f, 2, c.arg[0]), put_i16(f, 4, c.arg[1]); break;
    case CommandCode::kLambdaZApply: put_i16(f, 2, c.arg[0]); break;
    case CommandCode::kSelectMode: f.data[2] = static_cast<std::uint8_t>(c.mode); break;
  }
  seal(f);
  return f;
}

CanFrame encode_time_sync(const TimeSync& s, const InputCodecConfig& cfg) noexcept {
  CanFrame f;
  f.id = cfg.time_sync_id;
  f.len = 8;
  f.data[0] = s.counter;
  for (int i = 0; i < 5; ++i) f.data[1 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((s.fc_time_us_mod % kMod40) >> (8 * i));
  seal(f);
  return f;
}

const char* to_string(TrackerMode m) {
  switch (m) {
    case TrackerMode::kBoth: return "both";
    case TrackerMode::kTracker1Only: return "tracker1";
    case TrackerMode::kTracker2Only: return "tracker2";
    case TrackerMode::kGyroOnly: return "gyro";
  }
  return "?";
}

std::uint64_t FcTimeUnwrapper::unwrap(std::uint64_t mod40) noexcept {
  mod40 %= kMod40;
  if (!have_) {
    have_ = true;
    full_ = mod40;
    return full_;
  }
  // Signed distance from the previous value within ±2^39.
  const std::uint64_t prev_mod = full_ % kMod40;
  std::int64_t delta = static_cast<std::int64_t>((mod40 - prev_mod) % kMod40);
  if (delta >= static_cast<std::int64_t>(kMod40 / 2)) delta -= static_cast<std::int64_t>(kMod40);
  full_ = static_cast<std::uint64_t>(static_cast<std::int64_t>(full_) + delta);
  return full_;
}

}  // namespace orientd::io
