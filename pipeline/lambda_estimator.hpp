// SPEC A.1: the relative orientation of the two trackers, Λ = (Q2)⁻¹ ⊗ Q1 = q_st2_from_st1,
// estimated in flight from the first simultaneous pair on.
//
// Λ starts at a prior: the ground value from the config (or a restored or commanded value), with
// a stated 1σ uncertainty per axis (fusion.lambda_ground_sigma_arcsec). Each pair gives
// Λ̃ = Q2⁻¹ ⊗ Q1 and, from the two trackers' accuracies at the current rate, its own 1σ per st1
// axis σp (≈ 2.8″ about the axis both trackers see well, ≈ 20″ about the other two). A sample
// further than the gate from the current Λ is not used (counted). The samples' deviations from
// the prior, δ_k = log(prior⁻¹ ⊗ Λ̃_k), are kept in a window that grows from the first pair up
// to `window_pairs` and then slides. The estimate is the per-axis weighted mean of the prior
// (weight 1/σg²) and the window (weights 1/σp,k²):
//     δ̂ = Σ δ_k/σp,k² / (1/σg² + Σ 1/σp,k²),   Λ = prior ⊗ exp(δ̂).
// So after N pairs an axis is known to about σp/√N, as the data allow, and a ground value far
// outside its uncertainty is forgotten within a few pairs. There is no waiting period: Λ is
// re-estimated after every pair while the window grows, then every `update_every` pairs. A
// candidate further than `accept_rad` from the ground (or restored, or commanded) value is
// refused and counted (a corrupted window or a wrong ground value, not a drift).
//
// A step in flight (tracker 2's mount shifted by a shock or a thermal snap) would otherwise be
// followed only as the window turns over (30 min), or not at all where the step is beyond the
// gate: so every sample, gated or not, also joins a short ring of the newest `lambda_step_pairs`,
// and the ring's per-axis median (robust to the outliers a tracker flags valid) is tested
// against the current Λ at χ² `lambda_step_chi2`, with the median's own variance (π/2·σp²/K),
// Λ's, and the two trackers' slow error (tracker.slow_sigma per axis and tracker: it does not
// average over the ring's seconds). Beyond it, Λ starts again as at start-up: the median as the
// prior with the ground value's 1σ, an empty window (counted: Result::kStep). A step that would
// take Λ further than `accept_rad` from the ground (or restored, or commanded) value is refused
// like any such candidate.
//
// The same medians measure the trackers' slow error (tracker.slow_sigma: periods of minutes,
// which Λ's 30 min window averages and a 20-pair median does not): the median's departure from
// Λ has the variance above, so its square less the white part is 2σ_slow² per axis (both
// trackers' errors are in Λ). Averaged over the newest 1800 medians (the step test's steps
// left out) and used from 120 on, in the step test and by both estimators wherever they use
// tracker.slow_sigma, when larger than the configured value: with the trackers' slow error
// beyond the configured 1″ the step test fired on it (at 3″ 2–4 false steps in 4 of 5 runs of
// 30 min, up to 8 at 4″), and the kalman kind's quiet motion model, matched to the innovations
// a 1″ slow error makes, grew to follow it (docs/estimator.md, "The trackers' slow error,
// measured"). The price: a step just below the test raises the measurement while it lasts, and
// so the test's threshold (docs/estimator.md gives the figures).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "pipeline/estimator_config.hpp"

namespace orientd {

class LambdaEstimator {
 public:
  // slow_sigma_rad: 1σ per axis of each tracker's slowly varying error (tracker.slow_sigma).
  LambdaEstimator(const FusionConfig& cfg, double slow_sigma_rad);

  enum class Result { kUsed, kGated, kUpdated, kUpdateRejected, kStep };
  // Feeds one simultaneous pair: the gate angle for a single sample, and that sample's 1σ per
  // st1 axis. `shared`: 2 when each tracker result is in two consecutive pairs (the kalman kind's
  // carried pairs), so the step test counts the newest samples as half as many independent ones.
  Result add_pair(const Quat& q_inertial_from_st1, const Quat& q_inertial_from_st2, double gate_rad,
                  const Vec3& sample_sigma_st1_rad, double shared = 1.0);

  // A pair the caller refused before Λ (the joint kind's pair gate): it joins the step test only
  // (kStep, kUpdateRejected, or kGated).
  Result add_rejected_pair(const Quat& q1, const Quat& q2, const Vec3& sample_sigma_st1_rad);

  // One Λ̃'s 1σ per st1 axis from the trackers' 1σ (each in its own axes, the same for both):
  // tracker 1's own, tracker 2's seen in st1 axes through the current Λ, and an isotropic extra
  // variance (a propagation's).
  Vec3 sample_sigma(const Vec3& tracker_sigma_rad, double extra_var_rad2) const;

  const Quat& lambda() const { return lambda_; }
  // A new prior (restored state or a command); clears the window. Refused (false) unless a unit
  // quaternion.
  [[nodiscard]] bool set_lambda(const Quat& l);
  bool in_flight() const { return in_flight_; }
  // 1σ of the current Λ per st1 axis: the prior's and the window's information together.
  Vec3 sigma_st1_rad() const { return information_.cwiseSqrt().cwiseInverse(); }
  // The trackers' slow error, variance per axis and tracker, as the estimators use it: the
  // configured value, or the measured one where that is larger (the class comment says how).
  double slow_var_rad2() const {
    return slow_pairs_ >= kSlowFirstPairs ? std::max(configured_slow_var_, 0.5 * twice_slow_var_mean_) : configured_slow_var_;
  }
  // The measurement itself, once kSlowFirstPairs medians are in (for status).
  std::optional<double> measured_slow_sigma_rad() const;

 private:
  struct Sample {
    Vec3 delta_rad;   // log(prior⁻¹ ⊗ Λ̃), st1 axes
    Vec3 weight;      // 1/σp² per axis
  };
  // The sample Λ̃ of a pair (hemisphere of the current Λ), joined to the step test's ring.
  Sample observe(const Quat& q1, const Quat& q2, const Vec3& sample_sigma, double shared, Quat& sample);
  // Whether the newest samples say Λ stepped; if so, starts again from their median (kStep), or
  // refuses a median beyond accept_rad (kUpdateRejected); kUsed: no step.
  Result step_test();
  void clear_window();
  // Adds one step-test median to the slow error's measurement (white_var: its variance less the
  // slow error's, per axis).
  void measure_slow(const Vec3& off, const Vec3& white_var);

  FusionConfig cfg_;
  // The trackers' slow error: measured over the newest kSlowMemoryPairs medians (a mean that
  // grows from the first until it is that long), used once kSlowFirstPairs are in.
  static constexpr int kSlowMemoryPairs = 1800;
  static constexpr int kSlowFirstPairs = 120;
  double configured_slow_var_ = 0.0;  // rad², per axis and tracker (tracker.slow_sigma)
  double twice_slow_var_mean_ = 0.0;  // 2σ_slow² per axis: Λ carries both trackers' slow errors
  int slow_pairs_ = 0;
  Quat anchor_;            // the ground, restored or commanded value: what accept_rad is from
  Quat prior_;
  Quat lambda_;
  bool in_flight_ = false;
  Vec3 information_;  // 1/σ² per axis of lambda_
  std::vector<Sample> ring_;
  std::size_t head_ = 0, size_ = 0;
  int since_update_ = 0;
  int since_recompute_ = 0;
  Vec3 sum_wd_ = Vec3::Zero(), sum_w_ = Vec3::Zero();  // Σ w·δ and Σ w over the window
  // The newest samples for the step test, gated or not (allocated once).
  std::vector<Sample> recent_;
  std::size_t recent_head_ = 0, recent_size_ = 0;
  std::vector<double> scratch_;  // one axis of recent_, for the median
};

}  // namespace orientd
