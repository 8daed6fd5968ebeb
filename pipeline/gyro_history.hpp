// A few seconds of integrated rate-sensor history, for relative rotations between any two
// instants (pairing trackers, propagation, gyro-only output) and mean raw signals over intervals
// (calibration). Fixed capacity, allocated once.
//
// Each entry holds the cumulative body rotation q_cum (reference frame, arbitrary origin) after
// the sample: q_cum,k = q_cum,k−1 ⊗ exp(½(ω_k−1 + ω_k)·Δt). Only relative rotations
// q_cum(ta)⁻¹ ⊗ q_cum(tb) are meaningful. Between samples the rotation is interpolated with the
// mean of the two samples' rates.
//
// Gaps. A sample that follows its predecessor by more than the caller's gap limit is pushed with
// `gap_before`: the interval is bridged at the rate the caller gives (the filtered rate, not one
// raw sample's: a single sample carries ≈ 1 °/s of noise, 4″ per missing sample period) and the
// entry's gap count goes up by one. A path that crosses a gap, ends inside one or runs further
// than `max_extrapolation` past the newest sample is not clean: it exists (so the output always
// has an attitude), but nothing may trust it. Past the newest sample, paths are extrapolated at
// the caller's rate too.
//
// The mean raw signal over an interval (calibration) must cover the interval evenly, or a few
// missing samples would exclude it: the caller says how many samples a gap lost, and the
// signal counts each at the mean of the gap's two edge samples (linear interpolation; exact
// for a rate that changes linearly across the gap). Lost 1 % of samples at random, every
// interval of a second or more used to miss more than 1 % of its time and the offsets stayed at
// their ground values all run.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"

namespace orientd {

struct CumulativeSignal {
  std::array<double, 3> u_sum{};  // Σ U over all samples so far, lost samples interpolated
  std::uint64_t count = 0;        // samples in u_sum, interpolated ones included
  Duration gap_time{};            // total length of the gaps so far
};

class GyroHistory {
 public:
  explicit GyroHistory(std::size_t capacity);
  // bridge_rate and lost_samples are used only with gap_before (the interval since the previous
  // sample): the rotation across it and the samples the signal interpolates there.
  void push(Timestamp t, const Vec3& omega_ref_rad_s, const std::array<double, 3>& u, bool gap_before = false,
            const Vec3& bridge_rate_rad_s = Vec3::Zero(), std::uint32_t lost_samples = 0);

  bool empty() const { return size_ == 0; }
  Timestamp oldest() const;
  Timestamp newest() const;

  // Cumulative rotation at t (interpolated; after the newest sample extrapolated at
  // `extrapolation_rate`); nullopt before the oldest entry or when empty.
  std::optional<Quat> cumulative_at(Timestamp t, const Vec3& extrapolation_rate_rad_s) const;
  // Rotation from ta to tb in the frame at ta: q_ref(tb) = q_ref(ta) ⊗ delta. Only on a clean
  // path (no gap between ta and tb, tb at most max_extrapolation past the newest sample).
  std::optional<Quat> delta(Timestamp ta, Timestamp tb, Duration max_extrapolation,
                            const Vec3& extrapolation_rate_rad_s) const;
  bool clean(Timestamp ta, Timestamp tb, Duration max_extrapolation) const;
  // The same rotation across bridged gaps too, if the gaps between ta and tb total at most
  // max_gap_time (a bridge is a constant-rate guess: fine for telling a degree-sized outlier).
  std::optional<Quat> bridged_delta(Timestamp ta, Timestamp tb, Duration max_extrapolation, Duration max_gap_time,
                                    const Vec3& extrapolation_rate_rad_s) const;
  // Σ U, count and gap time over samples with t_k ≤ t (nullopt before the oldest entry).
  std::optional<CumulativeSignal> signal_at(Timestamp t) const;
  std::uint64_t gaps() const { return gaps_; }

 private:
  struct Entry {
    Timestamp t;
    Vec3 omega;
    Quat q_cum;
    CumulativeSignal sig;
    std::uint64_t gaps;  // gaps before this entry since the start
  };
  const Entry& at(std::size_t i) const;  // 0 = oldest
  // Index of the last entry with t_k ≤ t, or size_ if none.
  std::size_t last_not_after(Timestamp t) const;
  std::vector<Entry> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Quat q_cum_ = quat_identity();
  CumulativeSignal sig_{};
  std::array<double, 3> last_u_{};
  std::uint64_t gaps_ = 0;
};

}  // namespace orientd
