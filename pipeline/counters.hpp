// Every loss and rejection the estimator makes, counted where it happens.
#pragma once

#include <cstdint>

namespace orientd {

struct EstimatorCounters {
  // gyro input
  std::uint64_t gyro_accepted = 0;
  std::uint64_t gyro_rejected_time = 0;     // duplicate or backwards time
  std::uint64_t gyro_rejected_value = 0;    // non-finite or outside the valid range
  std::uint64_t gyro_gaps = 0;              // gaps longer than max_gap
  // tracker input
  std::uint64_t tracker_received = 0;
  std::uint64_t tracker_flagged_invalid = 0;
  std::uint64_t tracker_rejected_id = 0;
  std::uint64_t tracker_rejected_quat = 0;   // non-finite or non-unit
  std::uint64_t tracker_rejected_time = 0;   // exposure after arrival, non-monotonic
  std::uint64_t tracker_rejected_stale = 0;  // too old on arrival
  std::uint64_t tracker_duplicate = 0;
  std::uint64_t tracker_out_of_order = 0;
  std::uint64_t tracker_outlier = 0;         // disagrees with gyro propagation
  std::uint64_t tracker_outlier_forced = 0;  // accepted after persistent disagreement
  // fusion
  std::uint64_t pairs_simultaneous = 0;
  std::uint64_t pairs_propagated = 0;
  std::uint64_t pairs_rejected = 0;          // pair disagreement gate
  std::uint64_t epochs_single1 = 0;
  std::uint64_t epochs_single2 = 0;
  std::uint64_t epochs_out_of_order = 0;
  std::uint64_t lambda_updates = 0;
  std::uint64_t lambda_rejected = 0;         // candidate Λ too far from the current one
  std::uint64_t lambda_samples_rejected = 0; // single Λ̃ outside the gate
  // calibration
  std::uint64_t offset_estimates = 0;
  std::uint64_t offset_rejected = 0;
  std::uint64_t offset_steps_detected = 0;
  std::uint64_t scale_estimates = 0;
  std::uint64_t scale_rejected = 0;
  // predictor
  std::uint64_t cond4_fail = 0;
  std::uint64_t cond6_fail = 0;
  std::uint64_t window_restarts = 0;         // tracker gap restarted the window
  // output
  std::uint64_t outputs = 0;
  std::uint64_t outputs_predict = 0;
  std::uint64_t outputs_gyro = 0;
  std::uint64_t outputs_single = 0;
  std::uint64_t outputs_none = 0;
};

}  // namespace orientd
