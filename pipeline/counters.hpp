// Every loss and rejection the estimator makes, counted where it happens.
//
// The list is written once, as an X-macro, so the struct, its text form and (later) status
// and telemetry cannot disagree on the names.
#pragma once

#include <cstdint>

#include "pipeline/samples.hpp"

namespace orientd {

#define ORIENTD_ESTIMATOR_COUNTERS(X) \
  /* gyro input */ \
  X(gyro_accepted) \
  X(gyro_rejected_time) /* duplicate or backwards time */ \
  X(gyro_rejected_value) /* non-finite or outside the valid range */ \
  X(gyro_gaps) /* gaps longer than max_gap */ \
  X(gyro_missing_samples) /* samples missing in those gaps (at the nominal rate) */ \
  /* tracker input */ \
  X(tracker_received) \
  X(tracker_flagged_invalid) \
  X(tracker_rejected_id) \
  X(tracker_rejected_quat) /* non-finite or non-unit */ \
  X(tracker_rejected_time) /* exposure after arrival (beyond the clock tolerance) */ \
  X(tracker_rejected_stale) /* too old on arrival */ \
  X(tracker_duplicate) \
  X(tracker_out_of_order) \
  X(tracker_outlier) /* disagrees with gyro propagation */ \
  X(tracker_outlier_cond4) /* fails condition (4) while the gyro sides with the fit */ \
  X(tracker_outlier_forced) /* accepted after persistent disagreement */ \
  /* fusion */ \
  X(pairs_simultaneous) \
  X(pairs_propagated) \
  X(pairs_rejected) /* pair disagreement gate */ \
  X(epochs_single1) \
  X(epochs_single2) \
  X(epochs_out_of_order) \
  X(lambda_updates) \
  X(lambda_rejected) /* candidate Λ too far from the current one */ \
  X(lambda_steps) /* Λ started again after a step (mount shift) */ \
  X(lambda_samples_rejected) /* single Λ̃ outside the gate */ \
  /* calibration */ \
  X(offset_estimates) \
  X(offset_rejected) \
  X(offset_steps_detected) \
  X(scale_estimates) \
  X(scale_rejected) \
  /* predictor */ \
  X(cond4_fail) \
  X(cond6_fail) \
  X(window_restarts) /* tracker gap restarted the window */ \
  X(window_restored) /* the epoch after a cut followed the old fit: the cut was noise */ \
  /* output */ \
  X(outputs) \
  X(outputs_predict) \
  X(outputs_gyro) \
  X(outputs_single) \
  X(outputs_none) \
  X(outputs_gyro_degraded) /* outputs flagged gyro-degraded (a gap in their gyro path, samples stopped) */ \
  /* kalman estimator */ \
  X(kalman_gyro_blocks) /* rate-sensor block means fused at the horizon */ \
  X(kalman_gyro_late) /* blocks that closed after the horizon had passed them */ \
  X(kalman_gyro_short) /* blocks with under half their samples (a gap's edges), not fused */ \
  X(kalman_rate_noise_raised) /* seconds with a rate sensor's noise taken above the configured model (measured in flight) */ \
  X(kalman_tracker_updates) /* tracker results applied at the horizon */ \
  X(kalman_tracker_gated) /* tracker results refused by the chi-square gate */ \
  X(kalman_model_switches) /* the outputs changed motion model (with and without the control residual) */ \
  X(kalman_tracker_late) /* tracker results exposed before the horizon (arrived too late) */ \
  X(kalman_offset_rewinds) /* refused after a manoeuvre start: back to before it, the offsets opened */ \
  X(kalman_false_starts_undone) /* a manoeuvre start the quiet model then predicted the trackers through */ \
  X(kalman_step_outputs) /* outputs from the quiet model with the offsets opened, after a start it explained */ \
  X(kalman_resets) /* the filter restarted from a tracker (start, or persistent gate refusals) */ \
  X(kalman_output_filter_resets) /* the output filter taken again from the horizon's, after refusing results it took */ \
  X(kalman_manoeuvre_starts) \
  X(kalman_motion_changes) /* the motion changed again within a manoeuvre (model re-opened) */ \
  X(kalman_manoeuvre_ends)

struct EstimatorCounters {
#define ORIENTD_COUNTER_FIELD(name) std::uint64_t name = 0;
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_COUNTER_FIELD)
#undef ORIENTD_COUNTER_FIELD
};

// Counts one output by source, and flags and counts it gyro-degraded if so.
inline void count_output(EstimatorOutput& out, bool gyro_degraded, EstimatorCounters& c) {
  if (gyro_degraded) {
    out.flags |= kFlagGyroDegraded;
    ++c.outputs_gyro_degraded;
  }
  ++c.outputs;
  switch (out.source) {
    case OutputSource::kPredict: ++c.outputs_predict; break;
    case OutputSource::kGyro: ++c.outputs_gyro; break;
    case OutputSource::kSingle: ++c.outputs_single; break;
    case OutputSource::kNone: ++c.outputs_none; break;
  }
}

}  // namespace orientd
