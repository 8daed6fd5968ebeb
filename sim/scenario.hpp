// Seeded simulation scenarios: truth, rate-sensor signals and tracker results, as the SPEC's
// CSV rows, plus the estimator config (ground values, not the truth) the daemon can load.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "config/orientd_config.hpp"
#include "pipeline/estimator.hpp"  // PersistentState
#include "pipeline/estimator_config.hpp"
#include "pipeline/feed_rule.hpp"
#include "pipeline/samples.hpp"
#include "sim/gyro_noise.hpp"

namespace orientd::sim {

struct Phase {
  std::string name;
  Timestamp start, end;  // [start, end)
};

struct GyroStep {
  double t_s;
  int sensor;                // 0..2
  double step_rad_s;         // offset step, in rate units
};

struct GyroGap {
  double start_s;
  double length_s;           // no rate-sensor samples over [start, start + length)
};

// orbital_jitter's attitude-control residual: per axis, sinusoids at log-uniform frequencies in
// this band (bench/prediction_floor computes what a predictor can do on it).
inline constexpr double kControlResidualLowHz = 0.005;
inline constexpr double kControlResidualHighHz = 0.1;
inline constexpr int kControlResidualTerms = 6;

// Defaults draw the errors wider than the estimator assumes (its ground values, its white
// tracker noise, its exact timing), so that a test on them shows what a user would get.
struct ScenarioSpec {
  // hold | orbital | orbital_jitter | constant | accel | slew | slew2. orbital_jitter: orbital
  // pointing plus an attitude-control residual (≈ 10″ RMS per axis, spectrum 0.005–0.1 Hz).
  std::string motion = "orbital";
  double duration_s = 600.0;
  std::uint64_t seed = 1;
  double max_rate_deg_s = 1.5;     // slews and accel
  Vec3 accel_axis = Vec3(1, 1, 1).normalized();  // accel: rate grows about this axis
  double slew_start_s = 120.0;
  double boresight_angle_deg = 90.0;
  double tracker2_offset_s = 0.0;  // exposure offset of tracker 2 (0: synchronised)
  double tracker_delay_s = 1.0;    // delivery one tick after exposure
  double tracker_delay_jitter_s = 0.005;  // delivery delay varies uniformly by ± this
  // A slowly varying tracker error on top of the white noise (optics, thermal): per tracker and
  // axis, independent, 1σ this, periods of 1–10 minutes.
  double tracker_lf_sigma_arcsec = 1.0;
  double tracker_loss_probability = 0.005;  // per result: never delivered
  double tracker_sigma_growth_per_deg_s = 0.5;
  Vec3 tracker_sigma_arcsec = Vec3(2.0, 2.0, 20.0);
  double outlier_probability = 0.0;  // per tracker sample, flagged valid
  double dropout_start_s = -1.0;     // both trackers invalid over [start, start + length)
  double dropout_length_s = 0.0;
  double tracker2_dead_after_s = -1.0;  // tracker 2 silent from then on
  double tracker2_back_after_s = -1.0;  // ... and back from then (≥ 0: an outage, not a death)
  // Tracker 2's mounting turns by this rotation vector (its own axes, arcsec) from then on (≥ 0):
  // a mount shift after a shock or a thermal snap, so the true Λ steps.
  double tracker2_shift_at_s = -1.0;
  Vec3 tracker2_shift_arcsec = Vec3::Zero();
  std::vector<GyroStep> gyro_steps;
  std::vector<GyroGap> gyro_gaps;
  double gyro_time_jitter_s = 20e-6;        // each sample taken up to ± this off its stamp
  double gyro_missing_probability = 5e-5;   // per edge: the sample is missing (one per ≈ 30 s)
  double control_residual_arcsec = 10.0;    // orbital_jitter: RMS per axis
  // Rate sensors: truth differs from the ground values in the config by these (1σ, per seed).
  double scale_error_rel = 0.003;
  double offset_error_arcsec_s = 30.0;
  double misalignment_arcsec = 30.0;
  double bias_walk_arcsec_s_per_sqrt_s = 0.05;
  double lambda_ground_error_arcsec = 20.0;  // ground Λ vs true mounting: 1σ per axis, any direction
  GyroNoiseParams noise = default_gyro_noise();
  bool jitter = true;
  // The feed rule of the config the scenario is run with (the shipped defaults): the in-memory
  // runs feed by it, and truth rows are written on its output grid j·period + phase.
  FeedRule feed = feed_rule(OrientdConfig{});
  // Overrides the truth grid's phase when ≥ 0 (0 ≤ offset < period): the live daemon puts the
  // rate-sensor edges half a sample period off its output grid and needs the truth on that grid.
  double truth_offset_s = -1.0;
  // The estimator config the scenario starts from; the simulator then sets what it simulates
  // (ground Λ of its mounting, tracker accuracies) and keeps the rest (ground k, b, axes, filters).
  EstimatorConfig base_config{};
  // Not simulated: a state the estimator is given before the run (run_scenario), as the daemon
  // restores its state file; e.g. what an earlier run of the same units ended with.
  std::optional<PersistentState> restored;
  // Polled during generation (may be null, not owned): once true, generate() returns early with
  // ScenarioData::cancelled set. The daemon sets it when SIGTERM arrives during start-up.
  const std::atomic<bool>* cancel = nullptr;
};

struct ScenarioData {
  EstimatorConfig config;            // what the estimator is told (ground values)
  FeedRule feed;                     // the spec's feed rule: output grid and cutoff
  std::vector<GyroSample> gyro;
  std::vector<TrackerSample> trackers;  // in arrival order
  std::vector<io::TruthSample> truth;        // at the output instants of `feed`
  // Truth of what calibration should find, for evaluation.
  std::array<double, 3> true_scale_per_rad_s{};
  std::array<double, 3> true_offset_end{};   // offsets at the end of the run
  Quat true_lambda = quat_identity();  // at the end of the run (after a mount shift, the new one)
  std::vector<Phase> phases;            // named intervals for evaluation (slew phases, faults)
  bool cancelled = false;               // spec.cancel was set: the data is incomplete
};

ScenarioData generate(const ScenarioSpec& spec);

}  // namespace orientd::sim
