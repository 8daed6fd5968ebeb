// orientd: the attitude-sensing daemon. One sub-command per file (daemon/cli/README.md):
//   run           the live daemon (default: the built-in config with simulated sensors)
//   latency       the live daemon with a latency report (histograms, JSON, PNG, cyclictest)
//   status        ask the running daemon for its status
//   can-decode    decode output sets from a candump capture
//   feed-trackers test tool: time sync and trackers on CAN from a running daemon's simulated world
//   can-command   a command or time-sync frame for cansend
//   replay        the estimator on a virtual clock over recorded gyro.csv / trackers.csv
//   check-config  validate a config file and print the errors or the effective config
//   config-doc    the reference of every config key
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "daemon/cli/cli_suggest.hpp"
#include "daemon/cli/subcommands.hpp"

using namespace orientd;

int main(int argc, char** argv) {
  CLI::App app{"orientd: star-tracker + MEMS rate-sensor attitude daemon"};
  app.set_version_flag("--version", "orientd " ORIENTD_VERSION);
  app.require_subcommand(1);
  const Subcommand subcommands[] = {
      add_run_subcommand(app),         add_latency_subcommand(app),     add_status_subcommand(app),
      add_can_decode_subcommand(app),  add_feed_trackers_subcommand(app), add_can_command_subcommand(app),
      add_replay_subcommand(app),      add_check_config_subcommand(app), add_config_doc_subcommand(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // CLI11's message (or the help, rc 0)
    if (rc != 0) std::fputs(command_line_hint(app, std::vector<std::string>(argv + 1, argv + argc)).c_str(), stderr);
    return rc;
  }
  for (const Subcommand& s : subcommands)
    if (*s.app) return s.run();
  return 0;
}
