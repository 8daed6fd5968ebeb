// Validation of one input, shared by both estimators; each refusal is counted here, where it
// happens. Rate sensors: time order and the valid range, and gaps (missed edges) counted.
// Trackers: id, timing, the tracker's own flag, unit norm, duplicates and order against that
// tracker's newest accepted result.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "pipeline/counters.hpp"
#include "pipeline/estimator_config.hpp"
#include "pipeline/rate_sensors.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

enum class GyroCheckKind { kRefused, kAccepted, kAfterGap };

struct GyroCheck {
  GyroCheckKind kind;
  std::uint32_t lost_samples = 0;  // kAfterGap: the samples the gap lost at the nominal rate (≥ 1)
};

// `last` is the newest accepted sample's time. A gap (longer than max_gap, over 1.5 periods) is
// counted with the samples missing in it at the nominal rate, which the caller gets too.
inline GyroCheck gyro_acceptable(const GyroSample& s, const std::optional<Timestamp>& last, const RateSensorTriad& triad,
                                 const GyroConfig& cfg, EstimatorCounters& c) {
  if (last && s.t <= *last) return ++c.gyro_rejected_time, GyroCheck{GyroCheckKind::kRefused};
  if (!triad.in_range(s.u)) return ++c.gyro_rejected_value, GyroCheck{GyroCheckKind::kRefused};
  if (!last || s.t - *last <= cfg.max_gap) return GyroCheck{GyroCheckKind::kAccepted};
  ++c.gyro_gaps;
  const double lost = std::clamp(std::round((s.t - *last).to_seconds() * cfg.nominal_rate_hz - 1.0), 1.0, 4e9);
  const GyroCheck check{GyroCheckKind::kAfterGap, static_cast<std::uint32_t>(lost)};
  c.gyro_missing_samples += check.lost_samples;
  return check;
}

// True if `s` may be used; `last_valid` holds each tracker's newest accepted result.
inline bool tracker_acceptable(const TrackerSample& s, const InputLimits& limits,
                               const std::array<std::optional<TrackerSample>, 2>& last_valid, EstimatorCounters& c) {
  if (s.tracker != 1 && s.tracker != 2) return ++c.tracker_rejected_id, false;
  const auto& last = last_valid[static_cast<std::size_t>(s.tracker - 1)];
  if (s.t_exposure > s.t_arrival + limits.max_tracker_delay_error) return ++c.tracker_rejected_time, false;
  if (s.t_arrival - s.t_exposure > limits.max_tracker_age) return ++c.tracker_rejected_stale, false;
  if (!s.valid) return ++c.tracker_flagged_invalid, false;
  if (!is_unit_quaternion(s.q_inertial_from_st, limits.unit_norm_tol)) return ++c.tracker_rejected_quat, false;
  if (last) {
    if (s.t_exposure == last->t_exposure) return ++c.tracker_duplicate, false;
    if (s.t_exposure < last->t_exposure) return ++c.tracker_out_of_order, false;
  }
  return true;
}

}  // namespace orientd
