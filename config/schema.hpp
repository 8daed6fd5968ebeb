// The registry of configuration keys: one row per key, used by the loader, the TOML writer and
// the documentation test, so the three cannot drift apart.
#pragma once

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
};

const std::vector<KeySpec>& key_specs();

}  // namespace orientd::config_detail
