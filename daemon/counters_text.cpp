#include "daemon/counters_text.hpp"

#include <cstdio>

namespace orientd {

std::string format_counters(const EstimatorCounters& c) {
  std::string s;
  auto line = [&](const char* name, std::uint64_t v) {
    char b[96];
    std::snprintf(b, sizeof b, "  %-26s %llu\n", name, static_cast<unsigned long long>(v));
    s += b;
  };
  line("gyro_accepted", c.gyro_accepted);
  line("gyro_rejected_time", c.gyro_rejected_time);
  line("gyro_rejected_value", c.gyro_rejected_value);
  line("gyro_gaps", c.gyro_gaps);
  line("tracker_received", c.tracker_received);
  line("tracker_flagged_invalid", c.tracker_flagged_invalid);
  line("tracker_rejected_id", c.tracker_rejected_id);
  line("tracker_rejected_quat", c.tracker_rejected_quat);
  line("tracker_rejected_time", c.tracker_rejected_time);
  line("tracker_rejected_stale", c.tracker_rejected_stale);
  line("tracker_duplicate", c.tracker_duplicate);
  line("tracker_out_of_order", c.tracker_out_of_order);
  line("tracker_outlier", c.tracker_outlier);
  line("tracker_outlier_forced", c.tracker_outlier_forced);
  line("pairs_simultaneous", c.pairs_simultaneous);
  line("pairs_propagated", c.pairs_propagated);
  line("pairs_rejected", c.pairs_rejected);
  line("epochs_single1", c.epochs_single1);
  line("epochs_single2", c.epochs_single2);
  line("epochs_out_of_order", c.epochs_out_of_order);
  line("lambda_updates", c.lambda_updates);
  line("lambda_rejected", c.lambda_rejected);
  line("lambda_samples_rejected", c.lambda_samples_rejected);
  line("offset_estimates", c.offset_estimates);
  line("offset_rejected", c.offset_rejected);
  line("offset_steps_detected", c.offset_steps_detected);
  line("scale_estimates", c.scale_estimates);
  line("scale_rejected", c.scale_rejected);
  line("cond4_fail", c.cond4_fail);
  line("cond6_fail", c.cond6_fail);
  line("window_restarts", c.window_restarts);
  line("outputs", c.outputs);
  line("outputs_predict", c.outputs_predict);
  line("outputs_gyro", c.outputs_gyro);
  line("outputs_single", c.outputs_single);
  line("outputs_none", c.outputs_none);
  return s;
}

}  // namespace orientd
