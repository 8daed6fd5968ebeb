#include "pipeline/calibration.hpp"

#include <algorithm>
#include <cmath>

namespace orientd {

Calibration::Calibration(const CalibrationConfig& cfg, const RateSensorTriad& triad) : cfg_(cfg), triad_(triad) {
  reset_to_ground();
}

void Calibration::reset_to_ground() {
  state_ = {};
  state_.params = triad_.ground();
  offset_avg_ = {};
  scale_avg_ = {};
  size_ = head_ = 0;
  have_offset_end_ = false;
}

bool calibration_valid(const CalibrationState& s) {
  for (int i = 0; i < 3; ++i) {
    const double k = s.params.scale_per_rad_s[i];
    if (!std::isfinite(k) || !(k > 0.0) || !std::isfinite(s.params.offset[i])) return false;
    const double r = s.rate_noise.variance_ratio[i];
    if (!(r > 0.0 && r <= kMaxRateNoiseRatio)) return false;  // NaN fails both
  }
  const double m = s.rate_noise.measured_s;
  return m >= 0.0 && std::isfinite(m);
}

bool Calibration::import_state(const CalibrationState& s) {
  if (!calibration_valid(s)) return false;
  reset_to_ground();
  state_ = s;
  return true;
}

bool Calibration::offset_calibrated() const {
  return std::any_of(state_.offset_updates.begin(), state_.offset_updates.end(), [](auto n) { return n > 0; });
}
bool Calibration::scale_calibrated() const {
  return std::any_of(state_.scale_updates.begin(), state_.scale_updates.end(), [](auto n) { return n > 0; });
}

const CalibrationEpoch* Calibration::find_epoch_before(Timestamp t) const {
  // Newest epoch with time <= t.
  for (std::size_t i = 0; i < size_; ++i) {
    const auto& e = epochs_[(head_ + epochs_.size() - 1 - i) % epochs_.size()];
    if (e.t <= t) return &e;
  }
  return nullptr;
}

Calibration::Verdict Calibration::feed(Averager& a, double& value, double estimate, double gate, double max_step,
                                       int n) {
  if (std::fabs(estimate - value) > gate) {
    // Three consecutive outliers that agree with each other within the gate: a real step.
    if (a.suspect_count > 0 && std::fabs(estimate - a.suspects[0]) > gate) a.suspect_count = 0;
    a.suspects[a.suspect_count++] = estimate;
    if (a.suspect_count < 3) return Verdict::kRejected;
    a.size = 0;
    a.head = 0;
    double mean = 0;
    for (int i = 0; i < 3; ++i) {
      a.values[a.head] = a.suspects[i];
      a.head = (a.head + 1) % n;
      ++a.size;
      mean += a.suspects[i];
    }
    a.suspect_count = 0;
    value = mean / 3.0;
    return Verdict::kStep;
  }
  a.suspect_count = 0;
  a.values[a.head] = estimate;
  a.head = (a.head + 1) % n;
  if (a.size < n) ++a.size;
  double mean = 0;
  for (int i = 0; i < a.size; ++i) mean += a.values[i];
  mean /= a.size;
  value += std::clamp(mean - value, -max_step, max_step);
  return Verdict::kAccepted;
}

void Calibration::add_epoch(const CalibrationEpoch& e, EstimatorCounters& counters) {
  if (size_ > 0 && e.t <= epochs_[(head_ + epochs_.size() - 1) % epochs_.size()].t) return;
  const CalibrationEpoch* prev = size_ ? &epochs_[(head_ + epochs_.size() - 1) % epochs_.size()] : nullptr;
  const CalibrationEpoch* offset_start = find_epoch_before(e.t - cfg_.offset_interval + Duration::from_ms(100));
  epochs_[head_] = e;
  head_ = (head_ + 1) % epochs_.size();
  if (size_ < epochs_.size()) ++size_;
  if (!cfg_.enabled) return;
  const int n = std::clamp(cfg_.average_count, 1, 32);
  auto& p = state_.params;

  auto mean_rate = [](const CalibrationEpoch& a, const CalibrationEpoch& b) {
    return Vec3(log_rotvec(a.q_inertial_from_ref.conjugate() * b.q_inertial_from_ref) / (b.t - a.t).to_seconds());
  };

  // An interval with more than 10 % of it in gaps is not used: the mean signal interpolates lost
  // samples linearly across each gap (GyroHistory), which a change of rate inside a long gap
  // would bias. Scattered single lost samples (1 % of them: 2 % of the time in gaps) leave it
  // exact for a steady or uniformly accelerating rate.
  auto covered = [](const CalibrationEpoch& a, const CalibrationEpoch& b) {
    return (b.gap_time - a.gap_time).to_seconds() <= 0.1 * (b.t - a.t).to_seconds();
  };
  // Scale factor over the last interval.
  if (prev && prev->count < e.count && covered(*prev, e)) {
    const Duration span = e.t - prev->t;
    if (span <= cfg_.scale_interval + Duration::from_ms(100)) {
      const Vec3 w = mean_rate(*prev, e);
      const double cnt = static_cast<double>(e.count - prev->count);
      for (int i = 0; i < 3; ++i) {
        const double w_axis = triad_.axis(i).dot(w);
        if (std::fabs(w_axis) < cfg_.scale_min_rate_rad_s) continue;
        const double u_mean = (e.u_sum[i] - prev->u_sum[i]) / cnt;
        const double k_est = (u_mean - p.offset[i]) / w_axis;
        ++counters.scale_estimates;
        const double k = p.scale_per_rad_s[i];
        const auto v = feed(scale_avg_[i], p.scale_per_rad_s[i], k_est, cfg_.scale_outlier_rel * k,
                            cfg_.scale_max_step_rel * k, n);
        if (v == Verdict::kRejected) ++counters.scale_rejected;
        else ++state_.scale_updates[i];
      }
    }
  }

  // Zero offset over a longer steady interval, non-overlapping.
  if (offset_start && offset_start->count < e.count && covered(*offset_start, e) &&
      (!have_offset_end_ || offset_start->t >= last_offset_end_)) {
    const Duration span = e.t - offset_start->t;
    if (span >= cfg_.offset_interval - Duration::from_ms(100) && span <= cfg_.offset_interval * 2) {
      // Steadiness: the two halves must agree.
      const CalibrationEpoch* mid = find_epoch_before(offset_start->t + span / 2);
      const Vec3 w = mean_rate(*offset_start, e);
      bool steady = w.norm() < cfg_.offset_max_rate_rad_s;
      if (steady && mid && mid->t > offset_start->t && mid->t < e.t) {
        const Vec3 w1 = mean_rate(*offset_start, *mid);
        const Vec3 w2 = mean_rate(*mid, e);
        steady = (w2 - w1).norm() / (0.5 * span.to_seconds()) < cfg_.steady_max_accel_rad_s2;
      }
      if (steady) {
        last_offset_end_ = e.t;
        have_offset_end_ = true;
        const double cnt = static_cast<double>(e.count - offset_start->count);
        for (int i = 0; i < 3; ++i) {
          const double w_axis = triad_.axis(i).dot(w);
          const double u_mean = (e.u_sum[i] - offset_start->u_sum[i]) / cnt;
          const double k = p.scale_per_rad_s[i];
          const double b_est = u_mean - k * w_axis;
          ++counters.offset_estimates;
          const auto v = feed(offset_avg_[i], p.offset[i], b_est, cfg_.offset_outlier_rad_s * k,
                              cfg_.offset_max_step_rad_s * k, n);
          if (v == Verdict::kRejected) ++counters.offset_rejected;
          else ++state_.offset_updates[i];
          if (v == Verdict::kStep) ++counters.offset_steps_detected;
        }
      }
    }
  }
}

}  // namespace orientd
