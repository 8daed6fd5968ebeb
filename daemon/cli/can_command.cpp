// `orientd can-command`: the flight computer's side, for tests and integration: a command or
// time-sync frame in can-utils text, for cansend.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "daemon/cli/subcommands.hpp"
#include "io/command_codec.hpp"

namespace orientd {
namespace {

struct CanCommandOptions {
  std::string kind;
  std::vector<double> values;
  int counter = 0;
  int id = -1;  // -1: the codec's default IDs
};

// Λ correction: two frames (X, Y; then Z and apply), the second with the next counter.
int print_lambda(const CanCommandOptions& o, const io::InputCodecConfig& cc) {
  const auto counter = static_cast<std::uint8_t>(o.counter);
  std::int16_t v[3];
  for (int i = 0; i < 3; ++i) {
    const double counts = std::nearbyint(o.values[static_cast<std::size_t>(i)] / io::kLambdaLsbArcsec);
    if (!(counts >= -32768 && counts <= 32767)) return std::fprintf(stderr, "orientd can-command: Λ correction beyond ±3276.8″\n"), 2;
    v[i] = static_cast<std::int16_t>(counts);
  }
  std::printf("%s\n", io::to_can_text(io::encode_command({counter, io::CommandCode::kLambdaXY, {v[0], v[1]}}, cc)).c_str());
  std::printf("%s\n",
              io::to_can_text(io::encode_command({static_cast<std::uint8_t>(counter + 1), io::CommandCode::kLambdaZApply, {v[2], 0}}, cc))
                  .c_str());
  return 0;
}

int run_can_command(const CanCommandOptions& o) {
  io::InputCodecConfig cc;
  if (o.id >= 0) cc.command_id = cc.time_sync_id = static_cast<std::uint32_t>(o.id);
  const auto counter = static_cast<std::uint8_t>(o.counter);
  const std::size_t want = o.kind == "lambda" ? 3 : (o.kind == "time-sync" || o.kind == "mode") ? 1 : 0;
  if (o.values.size() != want) return std::fprintf(stderr, "orientd can-command: %s takes %zu value(s)\n", o.kind.c_str(), want), 2;
  if (o.kind == "reset-calibration") {
    std::printf("%s\n", io::to_can_text(io::encode_command({counter, io::CommandCode::kResetCalibration, {}}, cc)).c_str());
  } else if (o.kind == "mode") {
    const double m = o.values[0];
    if (!(m >= 0 && m < io::kTrackerModeCount && m == std::floor(m))) return std::fprintf(stderr, "orientd can-command: mode is 0, 1, 2 or 3\n"), 2;
    io::Command c{counter, io::CommandCode::kSelectMode, {}};
    c.mode = static_cast<io::TrackerMode>(static_cast<int>(m));
    std::printf("%s\n", io::to_can_text(io::encode_command(c, cc)).c_str());
  } else if (o.kind == "time-sync") {
    if (!(o.values[0] >= 0)) return std::fprintf(stderr, "orientd can-command: time must be ≥ 0 µs\n"), 2;
    std::printf("%s\n", io::to_can_text(io::encode_time_sync({counter, static_cast<std::uint64_t>(o.values[0])}, cc)).c_str());
  } else {
    return print_lambda(o, cc);
  }
  return 0;
}

}  // namespace

Subcommand add_can_command_subcommand(CLI::App& parent) {
  auto* cmd = parent.add_subcommand("can-command", "print a command or time-sync frame for cansend (the flight computer's side)");
  auto o = std::make_shared<CanCommandOptions>();
  cmd->add_option("kind", o->kind,
                  "reset-calibration | lambda X Y Z (arcsec) | mode M (0 both trackers, 1 tracker 1 only, 2 tracker 2 "
                  "only, 3 gyro only) | time-sync US")
      ->required()
      ->check(CLI::IsMember({"reset-calibration", "lambda", "mode", "time-sync"}));
  cmd->add_option("values", o->values, "arguments of the kind");
  cmd->add_option("--counter", o->counter, "frame counter (lambda uses it and the next)")->check(CLI::Range(0, 255));
  cmd->add_option("--id", o->id, "CAN ID (default: can.command_id / can.time_sync_id defaults)")->check(CLI::Range(0, 0x7FF));
  return {cmd, [o] { return run_can_command(*o); }};
}

}  // namespace orientd
