// The sub-commands of `orientd`: each adds itself (name, options, help) to the command line and
// says how it runs once the line is parsed. main.cpp only lists them. Each is defined in the file
// of its command (run_command.cpp, replay_command.cpp, …).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>

namespace orientd {

struct Subcommand {
  CLI::App* app = nullptr;    // parsed when *app is true
  std::function<int()> run;   // the exit code
};

Subcommand add_run_subcommand(CLI::App& parent);
Subcommand add_latency_subcommand(CLI::App& parent);
Subcommand add_status_subcommand(CLI::App& parent);
Subcommand add_can_decode_subcommand(CLI::App& parent);
Subcommand add_feed_trackers_subcommand(CLI::App& parent);
Subcommand add_can_command_subcommand(CLI::App& parent);
Subcommand add_replay_subcommand(CLI::App& parent);
Subcommand add_check_config_subcommand(CLI::App& parent);
Subcommand add_config_doc_subcommand(CLI::App& parent);

// Seconds given on the command line: a finite number, 0 or at least 1 µs (nan, inf, negatives and
// 1e-9 are refused with the option's name, not ignored).
const CLI::Validator& seconds_check();

}  // namespace orientd
