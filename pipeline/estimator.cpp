#include "pipeline/estimator.hpp"

#include "pipeline/joint_estimator.hpp"
#include "pipeline/kalman_estimator.hpp"

namespace orientd {

const char* to_string(OutputSource s) {
  switch (s) {
    case OutputSource::kPredict: return "predict";
    case OutputSource::kGyro: return "gyro";
    case OutputSource::kSingle: return "single";
    case OutputSource::kNone: break;
  }
  return "none";
}

std::unique_ptr<Estimator> make_estimator(const EstimatorConfig& cfg) {
  if (cfg.kind == "joint") return std::make_unique<JointEstimator>(cfg);
  if (cfg.kind == "kalman") return std::make_unique<KalmanEstimator>(cfg);
  return nullptr;
}

bool restore_state(Estimator& e, const PersistentState& s) { return e.import_calibration(s.calibration) && e.set_lambda(s.lambda); }

bool estimator_has_window(const EstimatorConfig& cfg) { return cfg.kind == "joint"; }

}  // namespace orientd
