// The run's estimator: built from its config (estimator.kind) and, with persist.enabled, given
// the calibration saved by the previous run for these same ground values. Anything wrong with
// the saved file is one warning and the ground values, never a failed start.
#pragma once

#include <memory>

#include "config/orientd_config.hpp"
#include "pipeline/estimator.hpp"

namespace orientd {

struct RunEstimator {
  std::unique_ptr<Estimator> estimator;  // null: unknown kind (the loader rejects those)
  CalibrationState ground_calibration{}; // before any saved calibration: what "reset" goes back to
  Quat ground_lambda = quat_identity();
};

RunEstimator make_run_estimator(const OrientdConfig& cfg, const EstimatorConfig& est_cfg);

}  // namespace orientd
