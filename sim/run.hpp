// A simulated scenario through the estimator in memory, evaluated against its truth: the loop
// that tests, benchmarks and the reproduction share.
#pragma once

#include <functional>

#include "pipeline/estimator.hpp"
#include "sim/evaluate.hpp"
#include "sim/scenario.hpp"

namespace orientd::sim {

struct ScenarioRun {
  ScenarioData data;
  std::vector<EstimatorOutput> outputs;
  EvalResult eval;
  EstimatorCounters counters{};
  CalibrationState calibration_end{};
  Quat lambda_end = quat_identity();
};

// Outputs before skip_s are left out of the statistics (start-up). The estimator first takes
// spec.restored if set (std::invalid_argument if it refuses it). on_output, if set, sees each
// output with the estimator right after it was produced (e.g. to read its calibration then).
ScenarioRun run_scenario(const ScenarioSpec& spec, double skip_s,
                         const std::function<void(const EstimatorOutput&, const Estimator&)>& on_output = {});

// The output rows as output.csv text.
std::string output_csv(const std::vector<EstimatorOutput>& outputs);

}  // namespace orientd::sim
