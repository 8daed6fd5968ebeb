// One scenario over several seeds, pooled: per-axis RMS as the root of the seeds' mean squares.
// The accuracy tests assert on it and bench/reproduce prints it, from the same runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/run.hpp"

namespace orientd::sim {

struct Pooled {
  Vec3 attitude_arcsec = Vec3::Zero();
  Vec3 rate_arcsec_s = Vec3::Zero();
  std::vector<PhaseResult> per_seed;
};

// Runs make(seed) for each seed, evaluates `phase` from skip_s on; `on_run` sees each run.
Pooled run_pooled(const std::vector<std::uint64_t>& seeds, const std::function<ScenarioSpec(std::uint64_t)>& make,
                  const std::string& phase, double skip_s, const std::function<void(const ScenarioRun&)>& on_run = {});

}  // namespace orientd::sim
