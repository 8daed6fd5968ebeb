// A typed difference of two configs, key by key from the key registry (config/schema.cpp), and
// the copy of what SIGHUP may change while the daemon runs (the keys marked reloadable there).
#pragma once

#include <string>
#include <vector>

#include "config/orientd_config.hpp"

namespace orientd {

struct ConfigChange {
  std::string key;        // dotted ("run.status_interval_s")
  std::string old_value;  // as the TOML writer writes them (file units)
  std::string new_value;
  bool reloadable = false;
};

// Every key whose value differs, in registry order.
std::vector<ConfigChange> config_changes(const OrientdConfig& old_cfg, const OrientdConfig& new_cfg);
// Copies every reloadable key's value from `from` into `to`; the rest of `to` is left alone.
void apply_reloadable(const OrientdConfig& from, OrientdConfig& to);
// The dotted names of the reloadable keys (for docs and messages).
std::vector<std::string> reloadable_keys();

}  // namespace orientd
