#pragma once

#include <string>

namespace orientd {

struct ReplayOptions {
  std::string config_path, gyro_path, trackers_path, output_path;
  bool print_counters = false;
};

// Loads config and inputs, replays, writes output.csv; prints a summary line and the counters.
int run_replay_command(const ReplayOptions& o);

}  // namespace orientd
