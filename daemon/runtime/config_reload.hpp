// SIGHUP: the config file is read again (with the same --set overrides); the keys the registry
// marks reloadable take their new values, and every other key that changed is named and refused
// (it is fixed at start-up: restart to apply it). A file that does not load changes nothing.
#pragma once

#include <string>
#include <vector>

#include "config/orientd_config.hpp"

namespace orientd {

struct ReloadOutcome {
  bool loaded = false;   // false: the file did not load; `live` is unchanged
  int applied = 0;
  int refused = 0;
};

// Messages go to stderr, one line per changed key and one summary.
ReloadOutcome reload_config(const std::string& path, const std::vector<std::string>& overrides, OrientdConfig& live);

}  // namespace orientd
