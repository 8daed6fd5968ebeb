// A few seconds of integrated rate-sensor history, for relative rotations between any two
// instants (pairing trackers, propagation, gyro-only output) and mean raw signals over intervals
// (calibration). Fixed capacity, allocated once.
//
// Each entry holds the cumulative body rotation q_cum (reference frame, arbitrary origin) after
// the sample: q_cum,k = q_cum,k−1 ⊗ exp(½(ω_k−1 + ω_k)·Δt). Only relative rotations
// q_cum(ta)⁻¹ ⊗ q_cum(tb) are meaningful. Between samples the rotation is interpolated with the
// later sample's rate, after the last sample extrapolated with the last rate.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"

namespace orientd {

struct CumulativeSignal {
  std::array<double, 3> u_sum{};  // Σ U over all samples so far
  std::uint64_t count = 0;
};

class GyroHistory {
 public:
  explicit GyroHistory(std::size_t capacity);
  void push(Timestamp t, const Vec3& omega_ref_rad_s, const std::array<double, 3>& u);

  bool empty() const { return size_ == 0; }
  Timestamp oldest() const;
  Timestamp newest() const;
  Vec3 newest_rate() const;

  // Cumulative rotation at t (interpolated/extrapolated); nullopt before the oldest entry or
  // when empty.
  std::optional<Quat> cumulative_at(Timestamp t) const;
  // Rotation from ta to tb in the frame at ta: q_ref(tb) = q_ref(ta) ⊗ delta.
  std::optional<Quat> delta(Timestamp ta, Timestamp tb) const;
  // Σ U and count over samples with t_k ≤ t (nullopt before the oldest entry).
  std::optional<CumulativeSignal> signal_at(Timestamp t) const;

 private:
  struct Entry {
    Timestamp t;
    Vec3 omega;
    Quat q_cum;
    CumulativeSignal sig;
  };
  const Entry& at(std::size_t i) const;  // 0 = oldest
  // Index of the last entry with t_k ≤ t, or size_ if none.
  std::size_t last_not_after(Timestamp t) const;
  std::vector<Entry> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Quat q_cum_ = quat_identity();
  CumulativeSignal sig_{};
};

}  // namespace orientd
