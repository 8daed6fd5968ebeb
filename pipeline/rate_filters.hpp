// SPEC B.2–B.3: angular rate at an output instant from the last T seconds of rate samples.
//
// Three linear filters over the window (t − T, t] ending at the output time t:
//   (a) mean            — lowest noise at constant rate, lags by ≈ a·T/2 under acceleration a;
//   (b) lsq             — straight line fitted by least squares, evaluated at t (no lag, noisier);
//   (c) ma_lsq          — a moving average of `ma_window` at every sample, each tagged at the middle
//                         of its own window (so it does not lag), then (b) on those averages.
// The adaptive choice (B.3): if |lsq − mean| > Δ, Δ = k_sigma · σ(lsq), the rate is changing and
// (c) is used, else (a). The paper decides per axis; then an acceleration that is large about
// the slew axis but shared out among the body axes stays below Δ on each of them, and the mean's
// lag a·T/2 (up to Δ, 86 ″/s by default) goes out on those axes. `kVector` (the default) decides
// once on the norm of the difference vector and switches all axes together; `kPerAxis` is the
// paper's rule. σ(lsq) is the configured 1σ of filter (b) at rest for the
// configured T (Table 1: 28.6 ″/s at 1 s); it is a property of the sensor noise, not estimated here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"

namespace orientd {

struct RateSample {
  Timestamp t;
  Vec3 omega_rad_s;
  std::uint32_t lost_before = 0;  // samples lost between the previous one and this (missed edges)
};

// Table 1 at T = 1 s, at rest: a 1 s mean of the rate sensors is off by 11.61 ″/s where the LSQ
// filter is off by 28.62 ″/s and the line fit on averages by 18.15 ″/s. Scaled by the configured
// σ(lsq), the figures the configuration implies for the sensors flown.
inline constexpr double kMeanOverLsqAt1s = 11.61 / 28.62;
inline constexpr double kMaLsqOverLsqAt1s = 18.15 / 28.62;

struct RateFilterConfig {
  Duration window = Duration::from_ms(1000);     // T
  Duration ma_window = Duration::from_ms(100);   // stage 1 of filter (c)
  double lsq_sigma_rad_s = 28.6 * kRadPerArcsec; // σ(ω_LSQ(T)) at rest, used by the switch
  double switch_k_sigma = 3.0;                   // Δ = k·σ
  // Hysteresis: once changing, the rate stays "changing" until the difference falls below this
  // fraction of Δ. Under a slew's acceleration (0.075 °/s², the mean lags ≈ 135 ″/s) the paper's
  // single threshold let noise drop the difference under Δ a few % of the time, and each such
  // output took the lagging mean: ≈ 30 ″/s RMS instead of filter (c)'s 18.
  double switch_exit_fraction = 0.75;
  enum class Switch { kVector, kPerAxis } switch_mode = Switch::kVector;
  // One sample's noise (Table 1's model: 3475 ″/s, almost all of it cancelling between
  // neighbouring samples). A lost sample leaves its share uncancelled in each filter, as the
  // filter's weight at the sample's place times this: the switch's Δ and the estimate's stated
  // 1σ take it (RateEstimate::lost_var_*).
  double sample_sigma_rad_s = 3475.0 * kRadPerArcsec;
};

struct RateEstimate {
  Vec3 mean_rad_s = Vec3::Zero();
  Vec3 lsq_rad_s = Vec3::Zero();
  Vec3 ma_lsq_rad_s = Vec3::Zero();
  Vec3 chosen_rad_s = Vec3::Zero();
  unsigned changing_axes = 0;  // bit i set: axis i used filter (c)
  std::size_t samples = 0;     // samples in the window (0: no estimate)
  bool partial = false;        // they cover less than half the window (a gap): the mean only
  // Lost samples inside the window (between samples present) and the variance per axis, in
  // (rad/s)², their uncancelled noise adds to the mean and to the line at t.
  std::size_t lost = 0;
  double lost_var_mean = 0.0;
  double lost_var_lsq = 0.0;
  // The variance of the rate this estimate chose, per axis: lost_var_lsq where it took a line.
  double lost_var_chosen(int axis) const { return changing_axes >> axis & 1u ? lost_var_lsq : lost_var_mean; }
};

// Fixed-capacity history of rate samples; the filters read it. Capacity is set once at
// construction (start-up) and never changes, so `push` and `evaluate` never allocate.
class RateFilterBank {
 public:
  RateFilterBank(const RateFilterConfig& cfg, std::size_t capacity);

  // Samples must arrive in increasing time (the caller validates); older ones are overwritten.
  void push(const RateSample& s);

  // Estimate at time t from samples with t_k ≤ t. With fewer than 3 samples in the window,
  // samples == 0 and the values are zero. `changing_before`: the previous estimate's
  // changing_axes (hysteresis of the switch). When the samples cover less than half the window
  // (after a gap), the line fits are not used: the mean of what is there, or nothing.
  // `mean_only` (a gap inside the window): no line fits, filter (a).
  RateEstimate evaluate(Timestamp t, unsigned changing_before = 0, bool mean_only = false) const;

  const RateFilterConfig& config() const { return cfg_; }
  std::size_t size() const { return size_; }

 private:
  const RateSample& at(std::size_t i) const;  // i = 0 oldest
  // Needs tag_s_[0, end − begin) filled with the present samples' times from t.
  double add_lost_variance(RateEstimate& est, std::size_t begin, std::size_t end, Timestamp t) const;
  RateFilterConfig cfg_;
  std::vector<RateSample> ring_;
  std::size_t head_ = 0;  // next write
  std::size_t size_ = 0;
  std::optional<Timestamp> newest_lossy_t_;  // the newest sample with lost_before > 0
  // Scratch for filter (c), sized at construction.
  mutable std::vector<double> tag_s_;
  mutable std::vector<Vec3> ma_;
};

}  // namespace orientd
