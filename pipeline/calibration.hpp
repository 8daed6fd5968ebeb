// SPEC C: in-flight calibration of the rate sensors' zero offsets b and scale factors k against
// the tracker attitudes.
//
// The reference rate over an interval between two tracker epochs is ω_ref = log(q_a⁻¹ ⊗ q_b)/Δt
// (the mean rate, exact for rotation about a fixed axis), projected on each sensitive axis; Ū is
// the mean raw signal over the same samples. Then, per sensor:
//   * steady and slow (|ω_ref| below offset_max_rate, no acceleration between the two halves):
//     instantaneous offset b̃ = Ū − k·ω_axis with the current k;
//   * |ω_axis| above scale_min_rate: instantaneous scale k̃ = (Ū − b)/ω_axis with the current b.
// The value in use is the moving mean of the last `average_count` accepted estimates, approached
// in bounded steps. Estimates far from the value in use are rejected as outliers, unless three in
// a row agree with each other: that is a step of the sensor (counted), and the value jumps.
#pragma once

#include <array>
#include <cstdint>

#include "pipeline/counters.hpp"
#include "pipeline/estimator_config.hpp"
#include "pipeline/rate_sensors.hpp"

namespace orientd {

// The rate sensors' noise as measured in flight (the kalman kind's learn_rate_noise), against
// the configured model: per sensor the mean Hadamard variance at 1 s over the model's, and the
// seconds of data behind that mean. Not a calibration against the ground values but a property
// of the units flown, kept across restarts so that each start does not learn it again (until it
// is learned, a detector told too little noise starts manoeuvres on noise). measured_s = 0 (the
// default, and what the joint kind reports unless it was given one) says nothing was measured.
struct RateNoiseState {
  std::array<double, 3> variance_ratio{1.0, 1.0, 1.0};
  double measured_s = 0.0;
};
// The largest variance ratio a state may carry: far beyond any unit that still works (the
// kalman kind takes at most 25), small enough that a corrupted value is refused.
inline constexpr double kMaxRateNoiseRatio = 100.0;

// Exportable / importable calibration (persisted across restarts by the daemon).
struct CalibrationState {
  SensorParams params{};
  std::array<std::uint32_t, 3> offset_updates{};
  std::array<std::uint32_t, 3> scale_updates{};
  RateNoiseState rate_noise{};
};

// Every k finite and positive and every b finite; the noise ratios finite in (0, 100] and the
// seconds behind them finite and not negative: what a restored or commanded state must be.
bool calibration_valid(const CalibrationState& s);

// One tracker epoch as calibration sees it.
struct CalibrationEpoch {
  Timestamp t;
  Quat q_inertial_from_ref;
  std::array<double, 3> u_sum{};  // Σ U over samples up to t
  std::uint64_t count = 0;
  Duration gap_time{};            // total gap time up to t (intervals with gaps are not used)
};

class Calibration {
 public:
  Calibration(const CalibrationConfig& cfg, const RateSensorTriad& triad);

  // Feed each accepted tracker epoch (in time order).
  void add_epoch(const CalibrationEpoch& e, EstimatorCounters& counters);

  const SensorParams& params() const { return state_.params; }
  const CalibrationState& state() const { return state_; }
  // Restored or commanded state; refused (false, state unchanged) unless every k is finite and
  // positive and every b finite.
  [[nodiscard]] bool import_state(const CalibrationState& s);
  void reset_to_ground();
  bool offset_calibrated() const;
  bool scale_calibrated() const;

 private:
  // Moving mean of instantaneous estimates with gating, step detection and bounded steps.
  struct Averager {
    std::array<double, 32> values{};
    int size = 0, head = 0;
    std::array<double, 3> suspects{};
    int suspect_count = 0;
  };
  enum class Verdict { kAccepted, kRejected, kStep };
  Verdict feed(Averager& a, double& value, double estimate, double gate, double max_step, int n);
  const CalibrationEpoch* find_epoch_before(Timestamp t) const;

  CalibrationConfig cfg_;
  const RateSensorTriad& triad_;
  CalibrationState state_;
  std::array<Averager, 3> offset_avg_{}, scale_avg_{};
  std::array<CalibrationEpoch, 64> epochs_{};
  std::size_t head_ = 0, size_ = 0;
  Timestamp last_offset_end_;
  bool have_offset_end_ = false;
};

}  // namespace orientd
