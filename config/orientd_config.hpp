// The whole configuration of orientd: one TOML file for the daemon, replay and the simulator's
// scenarios. Plain structs with defaults and units; validated once by `load_config`.
#pragma once

#include <string>
#include <vector>

#include "pipeline/estimator_config.hpp"

namespace orientd {

struct OutputConfig {
  double rate_hz = 10.0;            // output instants t_j = j / rate_hz on the monotonic timeline
};

struct OrientdConfig {
  EstimatorConfig estimator{};
  OutputConfig output{};
};

struct ConfigError {
  std::string where;    // "file:line:column" (or "file" when there is no position)
  std::string key;      // dotted key, may be empty for syntax errors
  std::string message;  // what is wrong and what is allowed
  std::string format() const;
};

struct ConfigResult {
  OrientdConfig config{};
  std::vector<ConfigError> errors;
  bool ok() const { return errors.empty(); }
};

// Parse and validate TOML text; `name` is used in error positions.
ConfigResult load_config_text(std::string_view text, const std::string& name);
ConfigResult load_config_file(const std::string& path);

// The effective configuration as TOML (every key, with units in comments). Loading the result
// gives the same config back.
std::string to_toml(const OrientdConfig& cfg);

// Every key: name, unit, default, range, meaning (for docs/config.md and its test).
struct KeyDoc {
  std::string key, type, unit, default_value, range, help;
};
std::vector<KeyDoc> config_keys();

}  // namespace orientd
