// Every parameter of the estimation core (SPEC A–D), as plain structs with defaults and units.
// Loaded and validated once by config/ (TOML); stages receive `const …Config&` and never re-check.
#pragma once

#include <array>
#include <string>

#include "pipeline/quat.hpp"
#include "pipeline/rate_filters.hpp"
#include "pipeline/time.hpp"

namespace orientd {

// One single-axis rate sensor: U = k·ω + b (U in the sensor's unit, e.g. mV).
struct RateSensorConfig {
  double scale_per_rad_s = 20.0 / kRadPerDeg;  // k: unit per rad/s (20 mV per °/s)
  double offset = 2500.0;                      // b: unit
  Vec3 axis_ref = Vec3::UnitX();               // sensitive axis in the reference frame (unit)
  double valid_min = 50.0;                     // U outside [valid_min, valid_max] is rejected
  double valid_max = 4950.0;
};

struct GyroConfig {
  std::array<RateSensorConfig, 3> sensors{};
  double nominal_rate_hz = 700.0;
  // A gap longer than this between samples is a gap (missed triggers): 1.75 nominal periods, so one
  // missing sample is one. The gyro path across a gap is bridged at the filtered rate and trusted
  // by nothing (pipeline/gyro_history.hpp).
  Duration max_gap = Duration::from_us(2500);
  // The newest sample may be this old at an output and the gyro path still be trusted: the feed
  // rule's cutoff plus max_gap (newer samples are not fed; older means samples are missing).
  // Not a key of its own: set from the feed rule (config/orientd_config.hpp, with_feed_rule).
  Duration max_extrapolation = Duration::from_us(5500);
  // 1σ per axis of the angle integrated from the rate samples over Δt, as σ·√Δt: Table 1's mean
  // over 1 s (11.6 ″/s) is 11.6″ after 1 s (9.3″ after 0.5 s; the √ law gives 8.5″).
  double angle_random_walk_rad_sqrt_s = 12.0 * kRadPerArcsec;
  RateFilterConfig filter{};
  GyroConfig() {
    sensors[0].axis_ref = Vec3::UnitX();
    sensors[1].axis_ref = Vec3::UnitY();
    sensors[2].axis_ref = Vec3::UnitZ();
  }
};

struct TrackerConfig {
  // 1σ accuracy about the tracker's X, Y and Z (boresight) axes at low rate.
  Vec3 sigma_rad = Vec3(2.0, 2.0, 20.0) * kRadPerArcsec;
  // Accuracy grows with the angular rate: σ(ω) = σ·(1 + growth·|ω| in °/s).
  double sigma_growth_per_deg_s = 0.5;
  // 1σ per axis of the part of each tracker's error that changes over minutes, not seconds
  // (low spatial frequency, thermal): it does not average out over a fit of a few seconds, so
  // both kinds add it to the 1σ they state with each output, and the kalman kind matches its
  // quiet motion model to the tracker innovations this error makes expected (adapt()). A floor:
  // both measure it from Λ's pairs and use the larger (pipeline/lambda_estimator.hpp).
  double slow_sigma_rad = 1.0 * kRadPerArcsec;
};

struct FusionConfig {
  Quat lambda_ground = quat_identity();      // Λ = q_st2_from_st1, ground value
  // 1σ per axis of the ground value (after launch and thermal cycling): the prior's weight.
  double lambda_ground_sigma_rad = 20.0 * kRadPerArcsec;
  int lambda_window_pairs = 1800;            // window of recent pairs: grows from the first, then slides
  int lambda_update_every = 60;              // once the window is full, re-estimate every N pairs
  double lambda_accept_rad = 120.0 * kRadPerArcsec;  // a new Λ within this of the prior (ground) value
  // A step of Λ in flight (tracker 2's mount shifted: a shock, a thermal snap): the per-axis
  // median of the newest `lambda_step_pairs` samples, gated or not, against the current Λ; beyond
  // χ² `lambda_step_chi2` (3 dof) Λ starts again from that median (pipeline/lambda_estimator.hpp).
  int lambda_step_pairs = 20;
  double lambda_step_chi2 = 40.0;
  double pair_gate_sigma = 6.0;              // pair disagreement gate (Mahalanobis, σ)
  Duration pair_tolerance = Duration::from_ms(2);    // "simultaneous" exposures
  Duration pair_wait = Duration::from_ms(200);       // wait for the partner after arrival
  Duration max_propagation = Duration::from_ms(600); // longest gyro propagation to pair
};

struct CalibrationConfig {
  bool enabled = true;
  double offset_max_rate_rad_s = 5.0 / 60.0 * kRadPerDeg;  // offset only below 5 ′/s
  double steady_max_accel_rad_s2 = 20.0 * kRadPerArcsec;  // "no acceleration detected" (per s²)
  Duration offset_interval = Duration::from_s(4);         // span of one offset estimate
  double scale_min_rate_rad_s = 0.2 * kRadPerDeg;          // scale only when |ω_axis| above this
  Duration scale_interval = Duration::from_s(1);
  int average_count = 20;                                  // moving mean of N estimates
  double offset_outlier_rad_s = 60.0 * kRadPerArcsec;      // |estimate − current| gate (ω units)
  double scale_outlier_rel = 0.02;                         // relative gate for k
  double offset_max_step_rad_s = 10.0 * kRadPerArcsec;     // bounded change per update
  double scale_max_step_rel = 0.002;
};

struct PredictorConfig {
  int order = 1;                                            // polynomial order 1 or 2
  int m0 = 4;                                               // minimum window (no prediction below)
  int m_max = 20;
  // Beyond the paper: besides the whole window, fits over the newest `shortest_window` epochs and
  // over their geometric mean with m_max compete; each axis predicts with the one whose
  // predictions of the new epochs have missed least over about `window_score_epochs` epochs
  // (Predictor). 0: the paper's single window.
  int shortest_window = 3;
  int window_score_epochs = 20;
  // Beyond the paper: the attitude-control residual the spacecraft flies with (RMS per axis, and
  // the loop's bandwidth above which it rolls off), for one more competing fit that predicts it
  // (pipeline/residual_model.hpp). 0: none. Needs the competing windows (shortest_window > 0).
  double residual_rms_rad = 10.0 * kRadPerArcsec;
  double residual_band_hz = 0.1;
  Vec3 accept_rad = Vec3::Constant(6.0 * kRadPerArcsec);    // ξ, condition (4), fused attitude
  Vec3 accept_single_rad = Vec3(6.0, 6.0, 60.0) * kRadPerArcsec;  // ξ with one tracker, its axes
  // ξ is at least this many σ of the residual (the epoch's noise and the fit's error at its time).
  double accept_sigma = 4.0;
  double gyro_agree_rad = 76.0 * kRadPerArcsec;             // ζ, condition (6)
  Duration max_horizon = Duration::from_s(5);               // no prediction further than this
  Duration max_epoch_gap = Duration::from_s(3);             // tracker gap that restarts the window
  // A tracker attitude further than this from the gyro propagation of the previous one is an
  // outlier (rejected and counted), not a change of motion.
  double outlier_rad = 120.0 * kRadPerArcsec;
};

struct InputLimits {
  double unit_norm_tol = 1e-6;                    // |‖q‖ − 1| allowed on tracker input
  Duration max_tracker_age = Duration::from_s(3); // arrival − exposure beyond this: stale
  Duration max_tracker_delay_error = Duration::from_ms(1);  // exposure after arrival: invalid
};

// `estimator.kind = "kalman"` (pipeline/kalman_estimator.hpp, docs/estimator.md).
struct KalmanConfig {
  // Rate-sensor samples are fused as block means of this length (on a fixed grid).
  Duration block = Duration::from_ms(50);
  // The fusion horizon trails the output instant by this much: tracker results exposed after it
  // are applied in time order; older ones are late (counted). Longer than the trackers' delivery
  // delay plus one output period.
  Duration horizon = Duration::from_ms(1250);
  // Rate-sensor noise, per sensor, from Table 1's fitted model: the correlated part as a
  // Gauss–Markov state (8.1 ″/s, τ 1 s), the rest as white at the 1 s scale (its mean over 1 s:
  // √(11.6² − 6.95²) ≈ 9.3 ″/s, where 6.95 is the Gauss–Markov part's 1 s mean).
  double rate_noise_1s_rad_s = 9.3 * kRadPerArcsec;
  // One sample's noise (the same model: 3475 ″/s, almost all of it cancelling between samples):
  // what a lost sample leaves uncancelled in a block's mean.
  double rate_noise_sample_rad_s = 3475.0 * kRadPerArcsec;
  double gm_sigma_rad_s = 8.1 * kRadPerArcsec;
  double gm_tau_s = 1.0;
  double bias_walk_rad_s_sqrt_s = 0.1 * kRadPerArcsec;  // offsets' random walk per √s
  // Motion model in quiet flight: α a Gauss–Markov process of this RMS and time constant (the
  // attitude-control residual); during a manoeuvre, α a random walk driven by white jerk.
  // The RMS starts at `accel_sigma_quiet` and is then matched to the data: the trackers'
  // normalised innovations, averaged over about `adapt_updates` results, should average 3 (their
  // degrees of freedom); above, the model is too quiet for this spacecraft, below, too loose. It
  // stays within [accel_sigma_min, accel_sigma_max].
  double accel_sigma_quiet_rad_s2 = 1.0 * kRadPerArcsec;
  double accel_sigma_min_rad_s2 = 0.01 * kRadPerArcsec;
  double accel_sigma_max_rad_s2 = 10.0 * kRadPerArcsec;
  double accel_tau_s = 1.0;
  int adapt_updates = 100;
  // The attitude-control residual (predictor.residual_rms / residual_band, the spacecraft's) as
  // this many second-order terms per axis on top of the smooth motion (0: none; at most
  // kKfResidualTerms, pipeline/kalman_filter.hpp).
  int residual_terms = 2;
  double jerk_manoeuvre_rad_s3_sqrt_hz = 8.0 * kRadPerArcsec;
  double accel_noise_rad_s2_sqrt_hz = 0.01 * kRadPerArcsec;
  // 1σ at start (or for a state not restored).
  double rate_sigma0_rad_s = 3.0 * kRadPerDeg;
  double accel_sigma0_rad_s2 = 0.2 * kRadPerDeg;
  double offset_sigma0_rad_s = 60.0 * kRadPerArcsec;
  double scale_sigma0_rel = 0.005;
  // Tracker χ² gate (3 degrees of freedom; 16.27 is p = 0.001).
  double gate_nis = 16.27;
  // This many results refused in a row, from both trackers, restart the filter; within
  // `change_window` of a change of model the detector made (a manoeuvre's start, or a change
  // within one), `restart_after_change_refusals` do: right after the rate sensors said the motion
  // changed, trackers that all disagree say the sensors were wrong (an offset step), and the
  // error grows by the step every second the restart waits.
  int restart_after_refusals = 4;
  int restart_after_change_refusals = 2;
  Duration change_window = Duration::from_s(5);
  // Manoeuvre detector: the rate-sensor innovations averaged over `detector_window`, as a χ²
  // with 3 degrees of freedom against their expected spread; above `detect_nis` on
  // `detect_confirm_blocks` blocks in a row the manoeuvre model is used until it has stayed
  // below for `manoeuvre_hold`.
  // Why 0.5 s: a step of acceleration Δa shows in the window's mean as Δa·T²/(2W) after T, so
  // it is seen after T ∝ √(W·σ_W), σ_W the rate noise of a W-long mean (18.5 ″/s at 0.5 s,
  // 11.6 at 1 s): 0.5 s sees it about 11 % sooner, and the filter's error grows as Δa·T until
  // then (its squared error over the onset as T³). Measured over 12 seeds of each slew: the
  // slew-axis rate error 20.5 → 15.7 ″/s (1.5 °/s) and 22.9 → 16.5 (2 °/s); in quiet flight
  // the rate error rises 0.57 → 0.77 ″/s, the cost of the detector's false alarms
  // (docs/estimator.md).
  Duration detector_window = Duration::from_ms(500);
  double detect_nis = 40.0;
  int detect_confirm_blocks = 1;  // ... on this many blocks in a row (KalmanEstimator::apply_block)
  Duration manoeuvre_hold = Duration::from_s(3);
  // ... and the estimated angular acceleration is below this (a slew's uniform acceleration
  // raises no innovations once followed, but is no quiet flight).
  double manoeuvre_end_accel_rad_s2 = 10.0 * kRadPerArcsec;
  // A manoeuvre seen ahead (by the output pass) starts with this 1σ of angular acceleration.
  double manoeuvre_accel_sigma_rad_s2 = 0.1 * kRadPerDeg;
  // Body rate faster than the filter can follow (wheel and structural jitter, above a few Hz):
  // added to the stated rate uncertainty, so that it says what a user can rely on.
  double rate_jitter_rad_s = 0.5 * kRadPerArcsec;
  // Restored calibration is trusted to this 1σ.
  double restored_offset_sigma_rad_s = 3.0 * kRadPerArcsec;
  double restored_scale_sigma_rel = 0.001;
};

struct EstimatorConfig {
  std::string kind = "kalman";                    // estimator selection ("joint" | "kalman")
  Quat q_ref_from_body = quat_identity();          // output (body) frame in the reference frame
  GyroConfig gyro{};
  TrackerConfig tracker{};
  FusionConfig fusion{};
  CalibrationConfig calibration{};
  PredictorConfig predictor{};
  InputLimits limits{};
  KalmanConfig kalman{};
  Duration gyro_history = Duration::from_s(4);     // kept for pairing and propagation
};

}  // namespace orientd
