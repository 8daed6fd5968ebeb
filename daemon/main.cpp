// orientd: the attitude-sensing daemon. Subcommands:
//   replay        the estimator on a virtual clock over recorded gyro.csv / trackers.csv
//   check-config  validate a config file and print the errors or the effective config
// (The live real-time runtime `run` and `latency` are issue 3.)
#include <CLI/CLI.hpp>
#include <cstdio>

#include "config/orientd_config.hpp"
#include "daemon/replay_command.hpp"

using namespace orientd;

int main(int argc, char** argv) {
  CLI::App app{"orientd: star-tracker + MEMS rate-sensor attitude daemon"};
  app.require_subcommand(1);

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

  CLI11_PARSE(app, argc, argv);
  if (*replay) return run_replay_command(ro);
  if (*check) {
    const auto r = load_config_file(check_path);
    if (!r.ok()) {
      for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.format().c_str());
      std::fprintf(stderr, "%zu error(s)\n", r.errors.size());
      return 1;
    }
    std::fputs(to_toml(r.config).c_str(), stdout);
    return 0;
  }
  return 0;
}
