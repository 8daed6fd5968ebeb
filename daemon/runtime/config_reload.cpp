#include "daemon/runtime/config_reload.hpp"

#include <cstdio>

#include "config/diff.hpp"

namespace orientd {

ReloadOutcome reload_config(const std::string& path, const std::vector<std::string>& overrides, OrientdConfig& live) {
  ReloadOutcome o;
  const ConfigResult r = path.empty() ? load_config_text(embedded_default_config(), "<built-in default.toml>", overrides)
                                      : load_config_file(path, overrides);
  if (!r.ok()) {
    std::fprintf(stderr, "orientd: SIGHUP: %s not reloaded (%zu error(s)); first: %s\n", path.c_str(), r.errors.size(),
                 r.errors.front().format().c_str());
    return o;
  }
  o.loaded = true;
  for (const ConfigChange& c : config_changes(live, r.config)) {
    if (c.reloadable) {
      ++o.applied;
      std::fprintf(stderr, "orientd: SIGHUP: %s = %s applied\n", c.key.c_str(), c.new_value.c_str());
    } else {
      ++o.refused;
      std::fprintf(stderr, "orientd: SIGHUP: %s changed but is fixed at start-up: refused (restart to apply)\n", c.key.c_str());
    }
  }
  apply_reloadable(r.config, live);
  std::fprintf(stderr, "orientd: SIGHUP: reloaded %s: %d applied, %d refused\n", path.empty() ? "the built-in default" : path.c_str(),
               o.applied, o.refused);
  return o;
}

}  // namespace orientd
