#include "daemon/runtime/estimator_setup.hpp"

#include <cstdio>

#include "daemon/services/state_file.hpp"

namespace orientd {

RunEstimator make_run_estimator(const OrientdConfig& cfg, const EstimatorConfig& est_cfg) {
  RunEstimator r;
  r.estimator = make_estimator(est_cfg);
  if (!r.estimator) return r;
  r.ground_calibration = r.estimator->calibration();
  r.ground_lambda = est_cfg.fusion.lambda_ground;
  if (!cfg.persist.enabled) return r;
  const std::string& path = cfg.persist.path;
  PersistentState st;
  std::string why;
  switch (load_state(path, est_cfg, st, why)) {
    case StateLoad::kLoaded:
      if (restore_state(*r.estimator, st)) {
        const auto& n = st.calibration.rate_noise;
        char noise[128] = "";
        if (n.measured_s > 0.0)
          std::snprintf(noise, sizeof noise, "; rate-sensor noise %.2f/%.2f/%.2fx the model's variance, over %.0f s", n.variance_ratio[0],
                        n.variance_ratio[1], n.variance_ratio[2], n.measured_s);
        std::fprintf(stderr, "orientd: calibration restored from %s (%u/%u/%u offset and %u/%u/%u scale updates%s)\n", path.c_str(),
                     st.calibration.offset_updates[0], st.calibration.offset_updates[1], st.calibration.offset_updates[2],
                     st.calibration.scale_updates[0], st.calibration.scale_updates[1], st.calibration.scale_updates[2], noise);
      } else {
        r.estimator = make_estimator(est_cfg);
        std::fprintf(stderr, "orientd: warning: the estimator refused the saved calibration; starting from the ground values\n");
      }
      break;
    case StateLoad::kMissing:
      std::fprintf(stderr, "orientd: no saved calibration at %s: starting from the ground values\n", path.c_str());
      break;
    case StateLoad::kRejected: {
      // Kept, not overwritten by the first save: it may hold a calibration a person wants back
      // (e.g. one written by a newer version).
      const Status aside = set_aside_rejected(path);
      std::fprintf(stderr, "orientd: warning: ignoring %s; kept as %s; starting from the ground values\n", why.c_str(),
                   aside ? rejected_path(path).c_str() : aside.message().c_str());
      break;
    }
    case StateLoad::kUnreadable:
      std::fprintf(stderr, "orientd: warning: %s: left alone and not saved over; starting from the ground values\n", why.c_str());
      break;
  }
  return r;
}

}  // namespace orientd
