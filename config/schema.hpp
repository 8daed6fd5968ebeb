// The registry of configuration keys: one row per key, used by the loader, the TOML writer and
// the documentation test, so the three cannot drift apart.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "config/orientd_config.hpp"

namespace orientd::config_detail {

enum class Kind { kDouble, kInt, kBool, kDuration, kVec3, kUnitVec3, kQuat, kEnum, kPath, kIfName };

struct KeySpec {
  std::string_view key;       // dotted path
  Kind kind;
  std::string_view unit;      // unit of the value in the file
  double min, max;            // allowed range in file units (per component for vectors)
  double scale;               // internal value = file value × scale
  std::string_view help;
  void* (*field)(OrientdConfig&);
  std::string_view choices = {};  // kEnum: '|'-separated
  // kEnum: store / read the index of the choice in the field.
  void (*set_choice)(void* field, int index) = nullptr;
  int (*get_choice)(const void* field) = nullptr;
  // SIGHUP may change it while the daemon runs (read only by the supervisor); every other key is
  // fixed at start-up (threads, rings, sources, estimator) and needs a restart.
  bool reloadable = false;
};

// The same key, reloadable on SIGHUP.
inline KeySpec reloadable(KeySpec k) {
  k.reloadable = true;
  return k;
}

// The key's value in `c` as the TOML writer writes it (file units).
std::string value_text(const KeySpec& s, OrientdConfig& c);

const std::vector<KeySpec>& key_specs();

}  // namespace orientd::config_detail
