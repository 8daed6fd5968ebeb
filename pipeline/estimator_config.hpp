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
};

struct FusionConfig {
  Quat lambda_ground = quat_identity();      // Λ = q_st2_from_st1, ground value
  // 1σ per axis of the ground value (after launch and thermal cycling): the prior's weight.
  double lambda_ground_sigma_rad = 20.0 * kRadPerArcsec;
  int lambda_window_pairs = 1800;            // window of recent pairs: grows from the first, then slides
  int lambda_update_every = 60;              // once the window is full, re-estimate every N pairs
  double lambda_accept_rad = 120.0 * kRadPerArcsec;  // a new Λ within this of the prior (ground) value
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

struct EstimatorConfig {
  std::string kind = "joint";                     // estimator selection ("joint")
  Quat q_ref_from_body = quat_identity();          // output (body) frame in the reference frame
  GyroConfig gyro{};
  TrackerConfig tracker{};
  FusionConfig fusion{};
  CalibrationConfig calibration{};
  PredictorConfig predictor{};
  InputLimits limits{};
  Duration gyro_history = Duration::from_s(4);     // kept for pairing and propagation
};

}  // namespace orientd
