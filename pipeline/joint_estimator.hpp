// The paper's estimator (SPEC A–D composed): tracker pair fusion → epochs; epochs feed Λ,
// calibration and the predictor; rate sensors feed the rate filters and the gyro history; each
// output instant gets the prediction when conditions (4) and (6) hold, else gyro integration
// from the newest epoch.
#pragma once

#include <optional>

#include "pipeline/calibration.hpp"
#include "pipeline/estimator.hpp"
#include "pipeline/gyro_history.hpp"
#include "pipeline/lambda_estimator.hpp"
#include "pipeline/pair_fusion.hpp"
#include "pipeline/predictor.hpp"
#include "pipeline/rate_filters.hpp"
#include "pipeline/rate_sensors.hpp"

namespace orientd {

class JointEstimator final : public Estimator {
 public:
  explicit JointEstimator(const EstimatorConfig& cfg);
  // Calibration holds a reference to triad_: not copyable or movable.
  JointEstimator(const JointEstimator&) = delete;
  JointEstimator& operator=(const JointEstimator&) = delete;

  void on_gyro(const GyroSample& s) override;
  void on_tracker(const TrackerSample& s) override;
  EstimatorOutput output_at(Timestamp t_j) override;

  const EstimatorCounters& counters() const override { return counters_; }
  CalibrationState calibration() const override { return calibration_.state(); }
  bool import_calibration(const CalibrationState& s) override { return calibration_.import_state(s); }
  Quat lambda() const override { return lambda_.lambda(); }
  bool set_lambda(const Quat& l) override { return lambda_.set_lambda(l); }
  std::optional<double> measured_slow_sigma_rad() const override { return lambda_.measured_slow_sigma_rad(); }

 private:
  enum class EpochKind { kFused, kSingle1, kSingle2 };
  struct Epoch {
    Timestamp t;
    Quat q_ref;          // attitude of the reference (st1) frame
    Vec3 sigma_rad;      // 1σ per reference axis
    EpochKind kind;
  };
  void resolve_pending(Timestamp now);
  void state_sigma(EstimatorOutput& out, const RateEstimate& rate, bool rate_uncertain) const;
  void track_prediction_error(const Epoch& e);
  void track_gyro_error(const Epoch& e, const Quat& q_prop);
  // The gyro path's error per axis expected at `age` past its anchor, from track_gyro_error.
  Vec3 gyro_path_sigma_rad(Duration age) const;
  double outlier_limit(Duration span, double scale) const;
  void resolve_tracker1(const TrackerSample& s1);
  void resolve_tracker2_alone(const TrackerSample& s2);
  void fuse(const TrackerSample& s1, const Quat& q2);
  // True when it re-estimated Λ.
  bool add_lambda_sample(const Quat& q1, const Quat& q2, const Vec3& tracker_sigma_rad, double extra_rad);
  void process_epoch(const Epoch& e);
  double rate_scale() const;  // tracker accuracy growth factor at the current (filtered) rate
  // Rotation between two instants from the rate sensors, only on a clean path (no gap).
  std::optional<Quat> gyro_delta(Timestamp ta, Timestamp tb) const;
  struct GyroAttitude {
    Quat q;      // reference frame in inertial space
    bool clean;  // no gap since the anchor epoch, not far past the newest sample
  };
  std::optional<GyroAttitude> gyro_attitude(Timestamp t, const Vec3& rate_ref) const;

  EstimatorConfig cfg_;
  RateSensorTriad triad_;
  RateFilterBank rates_;
  GyroHistory history_;
  LambdaEstimator lambda_;
  Calibration calibration_;
  Predictor predictor_;
  EstimatorCounters counters_{};

  std::optional<Timestamp> last_gyro_t_;
  Vec3 filtered_rate_ref_ = Vec3::Zero();  // the latest output's chosen rate, reference frame
  std::optional<Timestamp> last_gap_end_;  // first sample after the newest gap
  unsigned rate_changing_ = 0;             // the latest output's changing axes (switch hysteresis)
  std::array<std::optional<TrackerSample>, 2> last_valid_{};   // newest accepted sample per tracker
  std::array<std::optional<TrackerSample>, 2> pending_{};
  std::array<Timestamp, 2> paired_exposure_{};  // the exposures of the newest propagated pair
  std::optional<Epoch> last_epoch_;
  Vec3 unmodelled_rad2_per_s_ = Vec3::Zero();  // track_prediction_error
  Vec3 gyro_error_rad2_per_s2_ = Vec3::Zero();  // track_gyro_error: the path's rate error², per axis
  int gyro_error_samples_ = 0;
  // Accepted epochs since the last one reached along a clean or bridged gyro path (the last
  // measurement of the path's error), saturating; "too many" until the first.
  int epochs_since_gyro_evidence_ = 1 << 20;
  // Exposure of the newest epoch with each tracker in it (fused, or that tracker's alone).
  std::array<std::optional<Timestamp>, 2> newest_with_{};
  bool tracker_recent(int idx) const;  // within max_epoch_gap of the newest epoch
  int consecutive_outliers_ = 0;
  int consecutive_unfused_ = 0;  // epochs since the last fused pair
  int consecutive_pair_rejections_ = 0;
  // Anchor of gyro integration: the newest epoch and the cumulative rotation at its time.
  std::optional<Epoch> anchor_;
  Quat anchor_cum_ = quat_identity();
  std::uint32_t sequence_ = 0;
  std::uint64_t gyro_faults_at_last_output_ = 0;  // for kFlagGyroDegraded
};

}  // namespace orientd
