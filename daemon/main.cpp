// orientd: the attitude-sensing daemon. Subcommands:
//   replay        the estimator on a virtual clock over recorded gyro.csv / trackers.csv
//   run           the live daemon (default: the built-in config with simulated sensors)
//   latency       the live daemon with a latency report (histograms, JSON, PNG, cyclictest)
//   check-config  validate a config file and print the errors or the effective config
#include <CLI/CLI.hpp>
#include <cstdio>

#include "config/orientd_config.hpp"
#include "daemon/can_decode_command.hpp"
#include "daemon/cli_suggest.hpp"
#include "daemon/feed_command.hpp"
#include "daemon/latency_command.hpp"
#include "daemon/replay_command.hpp"
#include "daemon/run_command.hpp"
#include "daemon/status_socket.hpp"
#include "io/command_codec.hpp"

#include <cmath>
#include <cstdlib>
#include <vector>
#include <unistd.h>

using namespace orientd;

namespace {
// Seconds given on the command line: a finite number, 0 or at least 1 µs (nan, inf, negatives and
// 1e-9 are refused with the option's name, not ignored).
const CLI::Validator kSeconds(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return "not a finite number of seconds: " + text;
      if (v < 0) return "negative: " + text;
      if (v != 0 && v < 1e-6) return "below 1 µs: " + text;
      return {};
    },
    "SECONDS");
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orientd: star-tracker + MEMS rate-sensor attitude daemon"};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "run the live daemon");
  RunOptions rn;
  run->add_option("--config", rn.config_path, "config TOML (default: the built-in default, simulated sensors)");
  run->add_option("--duration", rn.duration_s, "seconds to run (overrides run.duration_s; 0: until SIGTERM)")->check(kSeconds);
  run->add_flag("--require-rt", rn.require_rt, "refuse to start without real-time scheduling and memory locking");
  run->add_option("--record", rn.record_dir, "record inputs, truth, outputs and the effective config in this directory");
  run->add_option("--out", rn.output_csv, "write output.csv here");
  run->add_option("--set", rn.overrides, "KEY=VALUE: set one config key on top of the config (repeatable), e.g. --set sim.slew_start_s=60")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("--no-frames", rn.no_frames, "do not print the output frames");
  run->add_flag("--quiet", rn.quiet, "no periodic status lines");
  std::string counters_mode = "all";
  run->add_option("--counters", counters_mode, "counters printed at the end: all, or only the nonzero ones")
      ->check(CLI::IsMember({"all", "nonzero"}))->capture_default_str();

  auto* lat = app.add_subcommand("latency", "run the live daemon and report its latencies");
  LatencyOptions lo;
  lat->add_option("--config", lo.run.config_path, "config TOML (default: the built-in default)");
  lat->add_option("--duration", lo.run.duration_s, "seconds to run (default 60)")->check(kSeconds);
  lat->add_flag("--require-rt", lo.run.require_rt, "refuse to start without real-time privileges");
  lat->add_option("--set", lo.run.overrides, "KEY=VALUE: set one config key on top of the config (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  lat->add_option("--report", lo.report_json, "JSON report to write")->capture_default_str();
  lat->add_option("--plot", lo.plot_png, "histogram PNG to write")->capture_default_str();
  lat->add_flag("--cyclictest", lo.cyclictest, "run cyclictest beside it (same CPU and priority as acquisition)");

  auto* st = app.add_subcommand("status", "ask the running daemon for its status");
  std::string status_socket, status_config;
  bool status_json = false;
  st->add_option("--socket", status_socket, "the daemon's status socket (default: status.socket of the config)");
  st->add_option("--config", status_config, "config whose status.socket to use (default: /etc/orientd/orientd.toml if present, else the built-in default)");
  st->add_flag("--json", status_json, "JSON instead of text");

  auto* dec = app.add_subcommand("can-decode", "decode output sets from a candump -L capture");
  CanDecodeOptions dopt;
  dec->add_option("file", dopt.path, "candump -L log")->required();
  dec->add_option("--base-id", dopt.base_id, "CAN ID of the first output frame")->capture_default_str();
  dec->add_flag("--fd", dopt.fd, "CAN FD sets");
  dec->add_flag("--print", dopt.print_sets, "print every decoded set");
  dec->add_option("--housekeeping-id", dopt.housekeeping_base_id, "also decode housekeeping sets from this base ID")
      ->check(CLI::Range(0, 0x7FF));
  dec->add_option("--truth", dopt.truth_path, "compare each output set with this truth.csv (a recording's, daemon clock)");
  dec->add_option("--fc-offset", dopt.fc_offset_s, "s: the flight computer's clock minus the daemon's (time tags after a sync)");
  dec->add_option("--skip", dopt.skip_s, "s: leave the first seconds of sets out of the comparison");
  dec->add_option("--until", dopt.until_s, "s: and every set after this many seconds");
  dec->add_option("--dbc", dopt.dbc_path, "decode every valid set again with this DBC (docs/orientd.dbc) and compare");

  auto* feed = app.add_subcommand("feed-trackers",
                                  "test tool: the flight computer's time sync and both trackers on CAN, from a running daemon's simulated world");
  FeedOptions fopt;
  feed->add_option("--config", fopt.config_path, "the daemon's config (same simulator)")->required();
  feed->add_option("--socket", fopt.status_socket, "the daemon's status socket")->required();
  feed->add_option("--interface", fopt.interface, "CAN interface")->capture_default_str();
  feed->add_option("--fc-offset", fopt.fc_offset_s, "s: the flight computer's clock minus CLOCK_MONOTONIC")->capture_default_str();
  feed->add_option("--duration", fopt.duration_s, "s to feed (default: until the simulated results run out)")->check(kSeconds);

  // The flight computer's side, for tests and integration: frames in can-utils text for cansend.
  auto* cmdc = app.add_subcommand("can-command", "print a command or time-sync frame for cansend (the flight computer's side)");
  std::string cmd_kind;
  int cmd_counter = 0, cmd_id = -1;
  std::vector<double> cmd_values;
  cmdc->add_option("kind", cmd_kind,
                   "reset-calibration | lambda X Y Z (arcsec) | mode M (0 both trackers, 1 tracker 1 only, 2 tracker 2 "
                   "only, 3 gyro only) | time-sync US")
      ->required()
      ->check(CLI::IsMember({"reset-calibration", "lambda", "mode", "time-sync"}));
  cmdc->add_option("values", cmd_values, "arguments of the kind");
  cmdc->add_option("--counter", cmd_counter, "frame counter (lambda uses it and the next)")->check(CLI::Range(0, 255));
  cmdc->add_option("--id", cmd_id, "CAN ID (default: can.command_id / can.time_sync_id defaults)")->check(CLI::Range(0, 0x7FF));

  auto* replay = app.add_subcommand("replay", "run the estimator over recorded inputs on a virtual clock");
  ReplayOptions ro;
  replay->add_option("--config", ro.config_path, "config TOML (the daemon's own format)")->required();
  replay->add_option("--gyro", ro.gyro_path, "gyro.csv")->required();
  replay->add_option("--trackers", ro.trackers_path, "trackers.csv")->required();
  replay->add_option("--out", ro.output_path, "output.csv to write")->required();
  replay->add_flag("--counters", ro.print_counters, "print every counter at the end");

  auto* check = app.add_subcommand("check-config", "validate a config file");
  std::string check_path;
  check->add_option("file", check_path, "config TOML")->required();

  auto* doc = app.add_subcommand("config-doc", "print the reference of every config key (docs/config.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // CLI11's message (or the help, rc 0)
    if (rc != 0) std::fputs(command_line_hint(app, std::vector<std::string>(argv + 1, argv + argc)).c_str(), stderr);
    return rc;
  }
  if (*doc) {
    std::printf("# Configuration reference\n\nOne TOML file configures the daemon, `orientd replay` and the simulator's "
                "scenarios. Every key is optional; unknown keys are errors. `orientd check-config FILE` validates a file "
                "and prints the effective configuration. `orientd run --set KEY=VALUE` (repeatable) sets one key on "
                "top of the file for one run, through the same validation: VALUE is TOML (`60`, `[1.0, 0.0, 0.0, 0.0]`) "
                "or a bare word taken as a string (`--set sim.motion=orbital`); a SIGHUP reload applies it again. "
                "This page is generated by `orientd config-doc` and checked "
                "against the loader by `tests/config/config_test.cpp`.\n\n"
                "Frames: the reference frame is tracker 1's instrument frame; quaternions are Hamilton, scalar first, "
                "and rotate vectors from the named frame into inertial.\n\n"
                "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n");
    for (const auto& k : config_keys())
      std::printf("| `%s` | %s | %s | `%s` | %s | %s |\n", k.key.c_str(), k.type.c_str(), k.unit.c_str(),
                  k.default_value.c_str(), k.range.c_str(), k.help.c_str());
    return 0;
  }
  if (*run) {
    rn.all_counters = counters_mode == "all";
    return run_run_command(rn);
  }
  if (*cmdc) {
    io::InputCodecConfig cc;
    if (cmd_id >= 0) cc.command_id = cc.time_sync_id = static_cast<std::uint32_t>(cmd_id);
    const auto counter = static_cast<std::uint8_t>(cmd_counter);
    const std::size_t want = cmd_kind == "lambda" ? 3 : (cmd_kind == "time-sync" || cmd_kind == "mode") ? 1 : 0;
    if (cmd_values.size() != want) return std::fprintf(stderr, "orientd can-command: %s takes %zu value(s)\n", cmd_kind.c_str(), want), 2;
    if (cmd_kind == "reset-calibration") {
      std::printf("%s\n", io::to_can_text(io::encode_command({counter, io::CommandCode::kResetCalibration, {}}, cc)).c_str());
    } else if (cmd_kind == "mode") {
      if (!(cmd_values[0] >= 0 && cmd_values[0] < io::kTrackerModeCount && cmd_values[0] == std::floor(cmd_values[0])))
        return std::fprintf(stderr, "orientd can-command: mode is 0, 1, 2 or 3\n"), 2;
      io::Command c{counter, io::CommandCode::kSelectMode, {}};
      c.mode = static_cast<io::TrackerMode>(static_cast<int>(cmd_values[0]));
      std::printf("%s\n", io::to_can_text(io::encode_command(c, cc)).c_str());
    } else if (cmd_kind == "time-sync") {
      if (!(cmd_values[0] >= 0)) return std::fprintf(stderr, "orientd can-command: time must be ≥ 0 µs\n"), 2;
      std::printf("%s\n", io::to_can_text(io::encode_time_sync({counter, static_cast<std::uint64_t>(cmd_values[0])}, cc)).c_str());
    } else {
      std::int16_t v[3];
      for (int i = 0; i < 3; ++i) {
        const double counts = std::nearbyint(cmd_values[static_cast<std::size_t>(i)] / io::kLambdaLsbArcsec);
        if (!(counts >= -32768 && counts <= 32767)) return std::fprintf(stderr, "orientd can-command: Λ correction beyond ±3276.8″\n"), 2;
        v[i] = static_cast<std::int16_t>(counts);
      }
      std::printf("%s\n", io::to_can_text(io::encode_command({counter, io::CommandCode::kLambdaXY, {v[0], v[1]}}, cc)).c_str());
      std::printf("%s\n", io::to_can_text(io::encode_command({static_cast<std::uint8_t>(counter + 1), io::CommandCode::kLambdaZApply, {v[2], 0}}, cc)).c_str());
    }
    return 0;
  }
  if (*dec) return run_can_decode_command(dopt);
  if (*feed) return run_feed_trackers_command(fopt);
  if (*st) {
    if (status_socket.empty()) {
      if (status_config.empty() && access("/etc/orientd/orientd.toml", R_OK) == 0) status_config = "/etc/orientd/orientd.toml";
      OrientdConfig c;
      if (!load_run_config(status_config, {}, -1, c)) return 1;
      status_socket = c.status.socket;
    }
    return run_status_command(status_socket, status_json);
  }
  if (*lat) return run_latency_command(lo);
  if (*replay) return run_replay_command(ro);
  if (*check) {
    const auto r = load_config_file(check_path);
    if (!r.ok()) {
      for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.format().c_str());
      std::fprintf(stderr, "%zu error(s)\n", r.errors.size());
      return 1;
    }
    std::fputs(to_toml(r.config).c_str(), stdout);
    std::fflush(stdout);
    // On stderr, so the effective config on stdout stays a loadable file.
    std::fprintf(stderr, "%s: valid (the effective configuration, every key, is above)\n", check_path.c_str());
    return 0;
  }
  return 0;
}
