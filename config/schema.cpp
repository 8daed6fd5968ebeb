#include "config/schema.hpp"

#include <limits>

namespace orientd::config_detail {
namespace {

void set_kind(void* f, int i) { *static_cast<std::string*>(f) = i == 0 ? "joint" : "kalman"; }
int get_kind(const void* f) { return *static_cast<const std::string*>(f) == "kalman" ? 1 : 0; }
void set_switch(void* f, int i) {
  *static_cast<RateFilterConfig::Switch*>(f) = i == 0 ? RateFilterConfig::Switch::kVector : RateFilterConfig::Switch::kPerAxis;
}
int get_switch(const void* f) {
  return *static_cast<const RateFilterConfig::Switch*>(f) == RateFilterConfig::Switch::kVector ? 0 : 1;
}

template <class E>
void set_enum(void* f, int i) {
  *static_cast<E*>(f) = static_cast<E>(i);
}
template <class E>
int get_enum(const void* f) {
  return static_cast<int>(*static_cast<const E*>(f));
}

constexpr double kAs = kRadPerArcsec;
#define FIELD(expr) [](OrientdConfig& c) -> void* { return &(c.expr); }
#define SENSOR(n)                                                                                              \
  KeySpec{"gyro.sensor" #n ".scale_per_deg_s", Kind::kDouble, "unit/(deg/s)", 1e-6, 1e9, 1.0 / kRadPerDeg,     \
          "ground scale factor k of rate sensor " #n " (U = k*omega + b)", FIELD(estimator.gyro.sensors[n - 1].scale_per_rad_s)}, \
  KeySpec{"gyro.sensor" #n ".offset", Kind::kDouble, "unit", -1e9, 1e9, 1.0,                                   \
          "ground zero offset b of rate sensor " #n, FIELD(estimator.gyro.sensors[n - 1].offset)},              \
  KeySpec{"gyro.sensor" #n ".axis", Kind::kUnitVec3, "-", -1.0, 1.0, 1.0,                                      \
          "sensitive axis of rate sensor " #n " in the reference (tracker 1) frame, unit vector",               \
          FIELD(estimator.gyro.sensors[n - 1].axis_ref)},                                                       \
  KeySpec{"gyro.sensor" #n ".valid_min", Kind::kDouble, "unit", -1e9, 1e9, 1.0,                                \
          "smallest valid raw signal of sensor " #n " (below: rejected, e.g. saturated)",                       \
          FIELD(estimator.gyro.sensors[n - 1].valid_min)},                                                      \
  KeySpec{"gyro.sensor" #n ".valid_max", Kind::kDouble, "unit", -1e9, 1e9, 1.0,                                \
          "largest valid raw signal of sensor " #n, FIELD(estimator.gyro.sensors[n - 1].valid_max)}

#define THREAD(name, what)                                                                                     \
  KeySpec{"threads." #name ".cpu", Kind::kInt, "-", -1, 1023, 1, "CPU the " what " thread is pinned to (-1: not pinned)", \
          FIELD(threads.name.cpu)},                                                                              \
  KeySpec{"threads." #name ".policy", Kind::kEnum, "-", 0, 0, 1, "scheduling policy of the " what " thread",      \
          FIELD(threads.name.policy), "other|fifo|rr", set_enum<SchedPolicy>, get_enum<SchedPolicy>},            \
  KeySpec{"threads." #name ".priority", Kind::kInt, "-", 0, 99, 1,                                               \
          "real-time priority of the " what " thread (1..99 for fifo/rr, 0 for other)", FIELD(threads.name.priority)}

}  // namespace

const std::vector<KeySpec>& key_specs() {
  static const std::vector<KeySpec> specs = {
      {"estimator.kind", Kind::kEnum, "-", 0, 0, 1, "estimator algorithm (joint: the paper's; kalman: the delayed-horizon filter)", FIELD(estimator.kind), "joint|kalman", set_kind, get_kind},
      {"estimator.q_ref_from_body", Kind::kQuat, "-", -1, 1, 1,
       "output (body) frame in the reference frame, [q0, q1, q2, q3] Hamilton scalar first", FIELD(estimator.q_ref_from_body)},
      {"estimator.gyro_history_s", Kind::kDuration, "s", 2.0, 30.0, 1, "rate history kept for pairing and propagation",
       FIELD(estimator.gyro_history)},
      {"output.rate_hz", Kind::kDouble, "Hz", 0.1, 100.0, 1, "output rate (instants t_j = j / rate + phase)", FIELD(output.rate_hz)},
      {"output.phase_s", Kind::kDuration, "s", 0.0, 10.0, 1,
       "offset of the output instants within the period (keep them off the kernel tick)", FIELD(output.phase)},

      {"gyro.nominal_rate_hz", Kind::kDouble, "Hz", 10.0, 10000.0, 1, "trigger rate of the rate sensors",
       FIELD(estimator.gyro.nominal_rate_hz)},
      {"gyro.max_gap_s", Kind::kDuration, "s", 1e-4, 1.0, 1,
       "a gap between samples longer than this is a gap: counted, bridged, trusted by nothing", FIELD(estimator.gyro.max_gap)},
      {"gyro.angle_random_walk_arcsec_sqrt_s", Kind::kDouble, "arcsec/sqrt(s)", 0.01, 36000.0, kAs,
       "1 sigma per axis of the gyro-integrated angle after 1 s (sigma * sqrt(dt)): weight of propagated pairs",
       FIELD(estimator.gyro.angle_random_walk_rad_sqrt_s)},
      {"gyro.filter.window_s", Kind::kDuration, "s", 0.05, 3.0, 1, "rate filter window T", FIELD(estimator.gyro.filter.window)},
      {"gyro.filter.ma_window_s", Kind::kDuration, "s", 0.005, 1.0, 1, "moving-average stage of filter (c)",
       FIELD(estimator.gyro.filter.ma_window)},
      {"gyro.filter.lsq_sigma_arcsec_s", Kind::kDouble, "arcsec/s", 0.01, 1e5, kAs,
       "1 sigma of the LSQ filter at rest for window T (the switch threshold is k_sigma times this)",
       FIELD(estimator.gyro.filter.lsq_sigma_rad_s)},
      {"gyro.filter.sample_sigma_arcsec_s", Kind::kDouble, "arcsec/s", 0.0, 360000.0, kAs,
       "1 sigma of one rate-sensor sample's noise: what a lost sample leaves uncancelled in the filters (widens the switch "
       "threshold and the stated rate 1 sigma)",
       FIELD(estimator.gyro.filter.sample_sigma_rad_s)},
      {"gyro.filter.switch_k_sigma", Kind::kDouble, "-", 0.5, 20.0, 1, "adaptive switch: use filter (c) when |lsq - mean| > k sigma",
       FIELD(estimator.gyro.filter.switch_k_sigma)},
      {"gyro.filter.switch_exit_fraction", Kind::kDouble, "-", 0.1, 1.0, 1,
       "adaptive switch hysteresis: once changing, back to the mean only below this fraction of k sigma",
       FIELD(estimator.gyro.filter.switch_exit_fraction)},
      {"gyro.filter.switch_mode", Kind::kEnum, "-", 0, 0, 1,
       "adaptive switch on the norm of the difference (vector, all axes together) or per axis (the paper)",
       FIELD(estimator.gyro.filter.switch_mode), "vector|axis", set_switch, get_switch},
      SENSOR(1), SENSOR(2), SENSOR(3),

      {"tracker.sigma_arcsec", Kind::kVec3, "arcsec", 0.01, 3600.0, kAs, "1 sigma of each tracker about its X, Y, Z (boresight)",
       FIELD(estimator.tracker.sigma_rad)},
      {"tracker.sigma_growth_per_deg_s", Kind::kDouble, "1/(deg/s)", 0.0, 100.0, 1,
       "accuracy growth with rate: sigma(w) = sigma (1 + growth |w|)", FIELD(estimator.tracker.sigma_growth_per_deg_s)},
      {"tracker.slow_sigma_arcsec", Kind::kDouble, "arcsec", 0.0, 3600.0, kAs,
       "1 sigma per axis of each tracker's slowly varying error (minutes: optics, thermal), a floor: both kinds measure it "
       "from the pairs in flight and use the larger (in the 1 sigma they state, Lambda's step test, the kalman kind's "
       "motion-model matching)",
       FIELD(estimator.tracker.slow_sigma_rad)},

      {"fusion.lambda_ground", Kind::kQuat, "-", -1, 1, 1, "ground relative orientation Lambda = Q2^-1 Q1 (q_st2_from_st1)",
       FIELD(estimator.fusion.lambda_ground)},
      {"fusion.lambda_window_pairs", Kind::kInt, "pairs", 10, 100000, 1, "sliding window for in-flight Lambda",
       FIELD(estimator.fusion.lambda_window_pairs)},
      {"fusion.lambda_ground_sigma_arcsec", Kind::kDouble, "arcsec", 0.1, 36000.0, kAs,
       "1 sigma per axis of lambda_ground (its weight against the in-flight pairs)", FIELD(estimator.fusion.lambda_ground_sigma_rad)},
      {"fusion.lambda_update_every", Kind::kInt, "pairs", 1, 100000, 1,
       "once the window is full, re-estimate Lambda every N pairs (every pair while it grows)",
       FIELD(estimator.fusion.lambda_update_every)},
      {"fusion.lambda_accept_arcsec", Kind::kDouble, "arcsec", 0.1, 36000.0, kAs,
       "refuse an in-flight Lambda further than this from lambda_ground (or the restored value)",
       FIELD(estimator.fusion.lambda_accept_rad)},
      {"fusion.lambda_step_pairs", Kind::kInt, "pairs", 5, 64, 1,
       "a step of Lambda in flight (a mount shift) is judged on the median of this many newest pairs", FIELD(estimator.fusion.lambda_step_pairs)},
      {"fusion.lambda_step_chi2", Kind::kDouble, "-", 10.0, 1e6, 1,
       "that median beyond this chi-square (3 dof) from Lambda: Lambda starts again from it", FIELD(estimator.fusion.lambda_step_chi2)},
      {"fusion.pair_gate_sigma", Kind::kDouble, "sigma", 1.0, 100.0, 1, "pair disagreement gate (Mahalanobis)",
       FIELD(estimator.fusion.pair_gate_sigma)},
      {"fusion.pair_tolerance_s", Kind::kDuration, "s", 0.0, 0.5, 1, "exposures this close are simultaneous",
       FIELD(estimator.fusion.pair_tolerance)},
      {"fusion.pair_wait_s", Kind::kDuration, "s", 0.0, 1.0, 1, "wait for the partner after arrival",
       FIELD(estimator.fusion.pair_wait)},
      {"fusion.max_propagation_s", Kind::kDuration, "s", 0.0, 2.0, 1, "longest gyro propagation to form a pair",
       FIELD(estimator.fusion.max_propagation)},

      {"kalman.block_s", Kind::kDuration, "s", 0.005, 0.5, 1, "kalman: rate-sensor samples are fused as block means of this length",
       FIELD(estimator.kalman.block)},
      {"kalman.horizon_s", Kind::kDuration, "s", 0.1, 5.0, 1,
       "kalman: the fusion horizon trails the output by this (longer than the trackers' delivery delay plus one period)",
       FIELD(estimator.kalman.horizon)},
      {"kalman.rate_noise_1s_arcsec_s", Kind::kDouble, "arcsec/s", 0.01, 36000.0, kAs,
       "kalman: 1 sigma of the 1 s mean of one rate sensor's noise, its Gauss-Markov part left out", FIELD(estimator.kalman.rate_noise_1s_rad_s)},
      {"kalman.rate_noise_sample_arcsec_s", Kind::kDouble, "arcsec/s", 0.0, 360000.0, kAs,
       "kalman: 1 sigma of one rate-sensor sample's noise (what a lost sample leaves uncancelled)", FIELD(estimator.kalman.rate_noise_sample_rad_s)},
      {"kalman.gm_sigma_arcsec_s", Kind::kDouble, "arcsec/s", 0.0, 36000.0, kAs,
       "kalman: 1 sigma of the correlated (Gauss-Markov) part of each rate sensor's noise", FIELD(estimator.kalman.gm_sigma_rad_s)},
      {"kalman.gm_tau_s", Kind::kDouble, "s", 0.01, 1000.0, 1, "kalman: its correlation time", FIELD(estimator.kalman.gm_tau_s)},
      {"kalman.offset_walk_arcsec_s_sqrt_s", Kind::kDouble, "arcsec/s/sqrt(s)", 0.0, 1000.0, kAs,
       "kalman: random walk of the rate sensors' zero offsets", FIELD(estimator.kalman.bias_walk_rad_s_sqrt_s)},
      {"kalman.accel_sigma_quiet_arcsec_s2", Kind::kDouble, "arcsec/s^2", 0.0001, 36000.0, kAs,
       "kalman: RMS angular acceleration of quiet flight at start (then matched to the tracker innovations)",
       FIELD(estimator.kalman.accel_sigma_quiet_rad_s2)},
      {"kalman.accel_sigma_min_arcsec_s2", Kind::kDouble, "arcsec/s^2", 0.0001, 36000.0, kAs,
       "kalman: the matched quiet-flight RMS acceleration stays at or above this", FIELD(estimator.kalman.accel_sigma_min_rad_s2)},
      {"kalman.accel_sigma_max_arcsec_s2", Kind::kDouble, "arcsec/s^2", 0.0001, 36000.0, kAs,
       "kalman: ... and at or below this", FIELD(estimator.kalman.accel_sigma_max_rad_s2)},
      {"kalman.accel_tau_s", Kind::kDouble, "s", 0.05, 1000.0, 1, "kalman: correlation time of quiet flight's angular acceleration",
       FIELD(estimator.kalman.accel_tau_s)},
      {"kalman.adapt_updates", Kind::kInt, "results", 1, 100000, 1,
       "kalman: tracker results the innovation matching averages over", FIELD(estimator.kalman.adapt_updates)},
      {"kalman.residual_terms", Kind::kInt, "-", 0, 2, 1,
       "kalman: the attitude-control residual (predictor.residual_rms_arcsec, residual_band_hz) as this many second-order "
       "terms per axis, in a second filter; the outputs carry it on the axes where it predicts the trackers better (0: none)",
       FIELD(estimator.kalman.residual_terms)},
      {"kalman.jerk_manoeuvre_arcsec_s3_sqrt_hz", Kind::kDouble, "arcsec/s^3/sqrt(Hz)", 0.0, 1e6, kAs,
       "kalman: white jerk driving the angular acceleration during a manoeuvre", FIELD(estimator.kalman.jerk_manoeuvre_rad_s3_sqrt_hz)},
      {"kalman.accel_noise_arcsec_s2_sqrt_hz", Kind::kDouble, "arcsec/s^2/sqrt(Hz)", 0.0, 1e6, kAs,
       "kalman: white angular acceleration on top of the motion model", FIELD(estimator.kalman.accel_noise_rad_s2_sqrt_hz)},
      {"kalman.gate_nis", Kind::kDouble, "-", 1.0, 1e6, 1,
       "kalman: a tracker result whose normalised innovation (3 dof) exceeds this is refused", FIELD(estimator.kalman.gate_nis)},
      {"kalman.restart_after_refusals", Kind::kInt, "results", 2, 1000, 1,
       "kalman: this many tracker results refused in a row, from both trackers, restart the filter",
       FIELD(estimator.kalman.restart_after_refusals)},
      {"kalman.restart_after_change_refusals", Kind::kInt, "results", 2, 1000, 1,
       "kalman: ... and this many within kalman.change_window_s of a change of model the manoeuvre detector made "
       "(an offset step shows as one)",
       FIELD(estimator.kalman.restart_after_change_refusals)},
      {"kalman.change_window_s", Kind::kDuration, "s", 0.0, 600.0, 1,
       "kalman: how long after a change of model the detector made the shorter restart count holds",
       FIELD(estimator.kalman.change_window)},
      {"kalman.rate_jitter_arcsec_s", Kind::kDouble, "arcsec/s", 0.0, 36000.0, kAs,
       "kalman: body rate faster than the filter follows (wheel, structure), added to the stated rate uncertainty",
       FIELD(estimator.kalman.rate_jitter_rad_s)},
      {"kalman.detect_window_s", Kind::kDuration, "s", 0.1, 3.0, 1,
       "kalman: manoeuvre detector: rate-sensor innovations averaged over this", FIELD(estimator.kalman.detector_window)},
      {"kalman.detect_nis", Kind::kDouble, "-", 1.0, 1e6, 1,
       "kalman: manoeuvre detector threshold on that average (chi-square, 3 dof)", FIELD(estimator.kalman.detect_nis)},
      {"kalman.detect_confirm_blocks", Kind::kInt, "blocks", 1, 64, 1,
       "kalman: ... crossed on this many rate-sensor blocks in a row before a manoeuvre starts",
       FIELD(estimator.kalman.detect_confirm_blocks)},
      {"kalman.manoeuvre_hold_s", Kind::kDuration, "s", 0.0, 60.0, 1,
       "kalman: a manoeuvre ends this long after the detector last fired ...", FIELD(estimator.kalman.manoeuvre_hold)},
      {"kalman.manoeuvre_end_accel_arcsec_s2", Kind::kDouble, "arcsec/s^2", 0.0, 1e6, kAs,
       "kalman: ... and once the estimated angular acceleration is below this", FIELD(estimator.kalman.manoeuvre_end_accel_rad_s2)},
      {"kalman.manoeuvre_accel_sigma_deg_s2", Kind::kDouble, "deg/s^2", 0.0, 100.0, kRadPerDeg,
       "kalman: 1 sigma of angular acceleration a manoeuvre seen ahead starts with", FIELD(estimator.kalman.manoeuvre_accel_sigma_rad_s2)},

      {"calibration.enabled", Kind::kBool, "-", 0, 1, 1, "in-flight calibration of k and b", FIELD(estimator.calibration.enabled)},
      {"calibration.offset_max_rate_arcmin_s", Kind::kDouble, "arcmin/s", 0.0, 600.0, kRadPerDeg / 60.0,
       "offsets are estimated only below this rate", FIELD(estimator.calibration.offset_max_rate_rad_s)},
      {"calibration.steady_max_accel_arcsec_s2", Kind::kDouble, "arcsec/s^2", 0.0, 1e5, kAs,
       "no acceleration detected below this", FIELD(estimator.calibration.steady_max_accel_rad_s2)},
      {"calibration.offset_interval_s", Kind::kDuration, "s", 1.0, 120.0, 1, "span of one offset estimate",
       FIELD(estimator.calibration.offset_interval)},
      {"calibration.scale_min_rate_deg_s", Kind::kDouble, "deg/s", 0.0, 100.0, kRadPerDeg,
       "scale factors are estimated only above this rate on the sensor's axis (both kinds)", FIELD(estimator.calibration.scale_min_rate_rad_s)},
      {"calibration.scale_interval_s", Kind::kDuration, "s", 0.5, 10.0, 1, "span of one scale estimate",
       FIELD(estimator.calibration.scale_interval)},
      {"calibration.average_count", Kind::kInt, "estimates", 1, 32, 1, "moving mean of this many instantaneous estimates",
       FIELD(estimator.calibration.average_count)},
      {"calibration.offset_outlier_arcsec_s", Kind::kDouble, "arcsec/s", 0.1, 1e5, kAs, "offset estimate outlier gate",
       FIELD(estimator.calibration.offset_outlier_rad_s)},
      {"calibration.scale_outlier_rel", Kind::kDouble, "-", 1e-5, 1.0, 1, "scale estimate outlier gate (relative)",
       FIELD(estimator.calibration.scale_outlier_rel)},
      {"calibration.offset_max_step_arcsec_s", Kind::kDouble, "arcsec/s", 0.001, 1e5, kAs, "largest offset change per update",
       FIELD(estimator.calibration.offset_max_step_rad_s)},
      {"calibration.scale_max_step_rel", Kind::kDouble, "-", 1e-6, 1.0, 1, "largest relative scale change per update",
       FIELD(estimator.calibration.scale_max_step_rel)},

      {"predictor.order", Kind::kInt, "-", 1, 2, 1, "polynomial order of the attitude fit", FIELD(estimator.predictor.order)},
      {"predictor.m0", Kind::kInt, "epochs", 2, 64, 1, "minimum window M0 (no prediction below)", FIELD(estimator.predictor.m0)},
      {"predictor.m_max", Kind::kInt, "epochs", 2, 64, 1, "maximum window Mmax", FIELD(estimator.predictor.m_max)},
      {"predictor.shortest_window", Kind::kInt, "epochs", 0, 64, 1,
       "fits over the newest this many epochs and over the geometric mean of this and Mmax compete with the whole window, per "
       "axis, by how well they predicted the new epochs (0: the paper's single window)",
       FIELD(estimator.predictor.shortest_window)},
      {"predictor.window_score_epochs", Kind::kInt, "epochs", 2, 1000, 1,
       "the competing fits are scored over about this many epochs (their mean miss; exponential after the first N); a shorter "
       "fit competes once scored on N and must beat a longer by sqrt(2/(2N-1))",
       FIELD(estimator.predictor.window_score_epochs)},
      {"predictor.residual_rms_arcsec", Kind::kDouble, "arcsec", 0.0, 3600.0, kAs,
       "the attitude-control residual the spacecraft flies with, RMS per axis: one more competing fit predicts it from the "
       "epochs (a random process flat per log-frequency from 0.005 Hz to predictor.residual_band_hz, rolling off above), "
       "with the competing windows (predictor.shortest_window > 0), and the kalman kind models it (kalman.residual_terms); "
       "0: none",
       FIELD(estimator.predictor.residual_rms_rad)},
      {"predictor.residual_band_hz", Kind::kDouble, "Hz", 0.01, 1.0, 1,
       "the attitude control loop's bandwidth: the residual rolls off above it (within 2x is enough)",
       FIELD(estimator.predictor.residual_band_hz)},
      {"predictor.accept_arcsec", Kind::kVec3, "arcsec", 0.01, 36000.0, kAs, "condition (4) threshold xi per axis, fused attitude",
       FIELD(estimator.predictor.accept_rad)},
      {"predictor.accept_single_arcsec", Kind::kVec3, "arcsec", 0.01, 36000.0, kAs,
       "condition (4) threshold with one tracker, in that tracker's axes", FIELD(estimator.predictor.accept_single_rad)},
      {"predictor.accept_sigma", Kind::kDouble, "sigma", 1.0, 100.0, 1,
       "condition (4): xi is at least this many sigma of the residual (epoch noise and fit error)",
       FIELD(estimator.predictor.accept_sigma)},
      {"predictor.gyro_agree_arcsec", Kind::kDouble, "arcsec", 0.01, 36000.0, kAs, "condition (6) threshold zeta",
       FIELD(estimator.predictor.gyro_agree_rad)},
      {"predictor.max_horizon_s", Kind::kDuration, "s", 0.1, 60.0, 1, "no prediction further ahead than this",
       FIELD(estimator.predictor.max_horizon)},
      {"predictor.max_epoch_gap_s", Kind::kDuration, "s", 1.0, 600.0, 1, "a tracker gap longer than this restarts the window",
       FIELD(estimator.predictor.max_epoch_gap)},
      {"predictor.outlier_arcsec", Kind::kDouble, "arcsec", 1.0, 36000.0, kAs,
       "a tracker epoch this far from the gyro propagation of the previous one is an outlier", FIELD(estimator.predictor.outlier_rad)},

      {"limits.unit_norm_tol", Kind::kDouble, "-", 1e-12, 0.1, 1, "allowed | |q| - 1 | of tracker quaternions",
       FIELD(estimator.limits.unit_norm_tol)},
      {"limits.max_tracker_age_s", Kind::kDuration, "s", 0.1, 30.0, 1, "tracker results older than this on arrival are stale",
       FIELD(estimator.limits.max_tracker_age)},
      {"limits.max_tracker_delay_error_s", Kind::kDuration, "s", 0.0, 1.0, 1, "exposure may lead arrival by at most this (clock error)",
       FIELD(estimator.limits.max_tracker_delay_error)},

      {"run.duration_s", Kind::kDuration, "s", 0.0, 86400.0, 1, "run this long, then exit cleanly (0: until SIGTERM)",
       FIELD(run.duration)},
      {"run.compute_lead_s", Kind::kDuration, "s", 0.0002, 0.05, 1, "the output thread wakes this long before t_j to compute",
       FIELD(run.compute_lead)},
      {"run.input_guard_s", Kind::kDuration, "s", 0.0, 0.05, 1,
       "a cycle uses inputs stamped up to t_j - compute_lead - input_guard (later ones: next cycle, counted late)",
       FIELD(run.input_guard)},
      {"run.send_spin_s", Kind::kDuration, "s", 0.0, 0.01, 1,
       "sleep until t_j - send_spin, then spin on the clock until t_j (takes the wake-up latency off the send time)",
       FIELD(run.send_spin)},
      {"run.send_deadline_s", Kind::kDuration, "s", 1e-5, 0.05, 1, "a frame set sent later than this after t_j is a deadline miss",
       FIELD(run.send_deadline)},
      reloadable({"run.status_interval_s", Kind::kDuration, "s", 0.1, 60.0, 1, "status line interval", FIELD(run.status_interval)}),
      reloadable({"run.heartbeat_timeout_s", Kind::kDuration, "s", 0.05, 10.0, 1,
                  "a real-time thread silent this long is unhealthy", FIELD(run.heartbeat_timeout)}),

      THREAD(acquisition, "700 Hz acquisition"), THREAD(trackers, "tracker reader"), THREAD(output, "10 Hz output"),
      {"threads.housekeeping_cpu", Kind::kInt, "-", -1, 1023, 1, "CPU of the supervisor thread (SCHED_OTHER; -1: any); the key keeps its first name, from before the supervisor was called so",
       FIELD(threads.housekeeping_cpu)},
      {"threads.lock_memory", Kind::kBool, "-", 0, 1, 1, "mlockall at start-up so no page fault stalls a real-time thread",
       FIELD(threads.lock_memory)},

      {"io.trigger", Kind::kEnum, "-", 0, 0, 1,
       "what wakes the acquisition thread (timer: an absolute-deadline timer at gyro.nominal_rate_hz; gpio: rising edges on gpio.chip/gpio.line)",
       FIELD(io.trigger), "timer|gpio", set_enum<TriggerKind>, get_enum<TriggerKind>},
      {"io.gyro", Kind::kEnum, "-", 0, 0, 1,
       "rate-sensor sample source (sim: the built-in simulator; ads8688: the ADC on adc.device, read on each trigger edge)",
       FIELD(io.gyro), "sim|ads8688",
       set_enum<GyroSourceKind>, get_enum<GyroSourceKind>},
      {"io.trackers", Kind::kEnum, "-", 0, 0, 1,
       "star-tracker source (sim: the built-in simulator; serial: tracker_link.device1/2 lines; can: tracker_link.can_* "
       "frames; docs/tracker-protocol.md)",
       FIELD(io.trackers), "sim|serial|can",
       set_enum<TrackerSourceKind>, get_enum<TrackerSourceKind>},
      {"io.output", Kind::kEnum, "-", 0, 0, 1, "where output frames go (stdout: can-utils text lines; none; can: SocketCAN can.interface)",
       FIELD(io.output), "stdout|none|can", set_enum<OutputSinkKind>, get_enum<OutputSinkKind>},

      {"gpio.chip", Kind::kPath, "-", 0, 0, 1, "GPIO character device of the sample-clock (trigger) line (io.trigger = \"gpio\")",
       FIELD(gpio.chip)},
      {"gpio.line", Kind::kInt, "-", 0, 1023, 1, "line offset of the sample-clock (trigger) line on gpio.chip", FIELD(gpio.line)},
      {"gpio.timeout_s", Kind::kDuration, "s", 0.002, 10.0, 1, "no edge this long is a trigger loss (counted, unhealthy)",
       FIELD(gpio.timeout)},

      {"adc.device", Kind::kPath, "-", 0, 0, 1, "spidev device of the ADS8688 (io.gyro = \"ads8688\")", FIELD(adc.device)},
      {"adc.speed_hz", Kind::kInt, "Hz", 100000, 17000000, 1, "SPI clock", FIELD(adc.speed_hz)},
      {"adc.range", Kind::kEnum, "-", 0, 0, 1, "input range of channels 0..2 (gyro.sensorN.offset and scale are in mV)",
       FIELD(adc.range), "bipolar10v24|bipolar5v12|bipolar2v56|unipolar10v24|unipolar5v12", set_enum<AdcRange>, get_enum<AdcRange>},

      {"tracker_link.device1", Kind::kPath, "-", 0, 0, 1, "serial line of tracker 1 (io.trackers = \"serial\")",
       FIELD(tracker_link.device1)},
      {"tracker_link.device2", Kind::kPath, "-", 0, 0, 1, "serial line of tracker 2", FIELD(tracker_link.device2)},
      {"tracker_link.baud", Kind::kInt, "baud", 9600, 4000000, 1, "line speed of both trackers (8N1, a termios speed)",
       FIELD(tracker_link.baud)},
      {"tracker_link.can_interface", Kind::kIfName, "-", 0, 0, 1, "SocketCAN interface of the trackers (io.trackers = \"can\")",
       FIELD(tracker_link.can_interface)},
      {"tracker_link.can_id1", Kind::kInt, "-", 0, 0x7FC, 1, "first of tracker 1's four CAN IDs", FIELD(tracker_link.can_id1)},
      {"tracker_link.can_id2", Kind::kInt, "-", 0, 0x7FC, 1, "first of tracker 2's four CAN IDs", FIELD(tracker_link.can_id2)},
      {"tracker_link.time", Kind::kEnum, "-", 0, 0, 1,
       "exposure time source (arrival: arrival - delivery_delay_s; fc_time: the result's time field is the flight "
       "computer's time in ns, mapped through the CAN time sync, which must be received first)",
       FIELD(tracker_link.time), "arrival|fc_time", set_enum<TrackerTimeSource>, get_enum<TrackerTimeSource>},
      {"tracker_link.delivery_delay_s", Kind::kDuration, "s", 0.0, 5.0, 1,
       "time from mid-exposure to the result's arrival: exposure time = arrival - this (time = \"arrival\")",
       FIELD(tracker_link.delivery_delay)},

      {"can.interface", Kind::kIfName, "-", 0, 0, 1, "SocketCAN interface of the flight computer's bus (io.output = \"can\")",
       FIELD(can.interface)},
      {"can.output_base_id", Kind::kInt, "-", 0, 0x7F9, 1, "CAN ID of the first output frame (classic: 7 IDs from it)",
       FIELD(can.output_base_id)},
      {"can.fd", Kind::kBool, "-", 0, 1, 1, "CAN FD: the output set as one 48-byte frame instead of six classic frames",
       FIELD(can.fd)},
      {"can.inputs", Kind::kBool, "-", 0, 1, 1, "receive time sync and commands from the flight computer (io.output = \"can\")",
       FIELD(can.inputs)},
      {"can.command_id", Kind::kInt, "-", 0, 0x7FF, 1, "CAN ID of the flight computer's commands", FIELD(can.command_id)},
      {"can.time_sync_id", Kind::kInt, "-", 0, 0x7FF, 1, "CAN ID of the flight computer's time sync", FIELD(can.time_sync_id)},
      {"can.housekeeping", Kind::kBool, "-", 0, 1, 1, "send the 1 Hz housekeeping set (io.output = \"can\")",
       FIELD(can.housekeeping)},
      {"can.housekeeping_base_id", Kind::kInt, "-", 0, 0x7F6, 1, "CAN ID of the first housekeeping frame (classic: 9 IDs from it)",
       FIELD(can.housekeeping_base_id)},

      {"persist.enabled", Kind::kBool, "-", 0, 1, 1, "save calibrated k, b, Lambda and the rate sensors' measured noise, and restore them at start-up",
       FIELD(persist.enabled)},
      {"persist.path", Kind::kPath, "-", 0, 0, 1, "the state file (written atomically)", FIELD(persist.path)},
      reloadable({"persist.interval_s", Kind::kDuration, "s", 1.0, 86400.0, 1, "save interval (also saved at shutdown)",
                  FIELD(persist.interval)}),

      {"status.enabled", Kind::kBool, "-", 0, 1, 1, "answer `orientd status` on a Unix socket", FIELD(status.enabled)},
      {"status.socket", Kind::kPath, "-", 0, 0, 1, "the status socket", FIELD(status.socket)},

      {"sim.motion", Kind::kEnum, "-", 0, 0, 1, "simulated motion", FIELD(sim.motion), "hold|orbital|constant|accel|slew|slew2|orbital_jitter",
       set_enum<SimMotion>, get_enum<SimMotion>},
      {"sim.seed", Kind::kInt, "-", 0, 2147483647, 1, "simulator seed", FIELD(sim.seed)},
      {"sim.max_rate_deg_s", Kind::kDouble, "deg/s", 0.0, 10.0, 1, "peak rate of slews and accelerations", FIELD(sim.max_rate_deg_s)},
      {"sim.slew_start_s", Kind::kDouble, "s", 0.0, 86400.0, 1, "slew start after the run begins", FIELD(sim.slew_start_s)},
      {"sim.outlier_probability", Kind::kDouble, "-", 0.0, 0.5, 1, "share of tracker results that are outliers flagged valid",
       FIELD(sim.outlier_probability)},
  };
  return specs;
}

#undef FIELD
#undef THREAD
#undef SENSOR

}  // namespace orientd::config_detail
