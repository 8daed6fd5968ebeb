// `orientd run`: the live daemon (config file or the built-in default with simulated sensors).
#pragma once

#include <string>
#include <vector>

#include "daemon/runtime/runtime.hpp"

namespace orientd {

struct RunOptions {
  std::string config_path;   // "" = the built-in default (config/default.toml compiled in)
  double duration_s = -1;    // < 0: run.duration_s from the config
  bool require_rt = false;
  std::string record_dir;
  std::string output_csv;
  std::vector<std::string> overrides;  // --set KEY=VALUE, on top of the config (also on SIGHUP)
  bool no_frames = false;
  bool quiet = false;
  bool all_counters = true;  // --counters all (default) or nonzero
};

// Loads and validates the config with the command-line overrides; prints errors. False on error.
bool load_run_config(const std::string& path, const std::vector<std::string>& overrides, double duration_s,
                     OrientdConfig& out);
int run_run_command(const RunOptions& o);

}  // namespace orientd
