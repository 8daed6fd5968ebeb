// The estimator interface: gyro and tracker samples in, "attitude and rate at t_j" out.
//
// Inputs are fed in time order (gyro by sample time, trackers by arrival time); output_at(t_j)
// may use only what was fed before it. Implementations are pure: no threads, I/O or clocks. Two
// kinds implement it, selected by `estimator.kind` in the config: the paper's joint estimator
// ("joint") and a multiplicative Kalman filter on a delayed horizon ("kalman", the default).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "pipeline/calibration.hpp"
#include "pipeline/counters.hpp"
#include "pipeline/estimator_config.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual void on_gyro(const GyroSample& s) = 0;
  virtual void on_tracker(const TrackerSample& s) = 0;
  virtual EstimatorOutput output_at(Timestamp t_j) = 0;

  virtual const EstimatorCounters& counters() const = 0;
  virtual CalibrationState calibration() const = 0;
  // Both refuse invalid values (false) and leave the estimator as it was.
  [[nodiscard]] virtual bool import_calibration(const CalibrationState& s) = 0;
  virtual Quat lambda() const = 0;
  [[nodiscard]] virtual bool set_lambda(const Quat& lambda_st2_from_st1) = 0;
  // The trackers' slowly varying error (1σ per axis and tracker) as measured in flight from the
  // pairs (pipeline/lambda_estimator.hpp); none until enough pairs are in.
  virtual std::optional<double> measured_slow_sigma_rad() const = 0;
};

// What the daemon's state file keeps of an estimator (persist.*), and what a simulated restart
// gives one: its calibration (the rate sensors' measured noise in it) and Λ.
struct PersistentState {
  CalibrationState calibration{};
  Quat lambda = quat_identity();
};
// Gives `e` a saved state, calibration then Λ. False if either is refused; the calibration may
// then already be taken, so a caller that refuses the state starts from a new estimator.
[[nodiscard]] bool restore_state(Estimator& e, const PersistentState& s);

// Builds the estimator named by cfg.kind; nullptr for an unknown kind (the loader rejects those).
std::unique_ptr<Estimator> make_estimator(const EstimatorConfig& cfg);

// Whether cfg.kind fits a window of M tracker results (the joint kind), so that an output's
// `window` means something to report; the kalman kind has none. The one place that knows which
// kinds do, for what reports M (the status line and `orientd status`).
bool estimator_has_window(const EstimatorConfig& cfg);

}  // namespace orientd
