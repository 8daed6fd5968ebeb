#include "daemon/runtime/calibration_saver.hpp"

#include <cstdio>

#include "daemon/services/state_file.hpp"

namespace orientd {

void CalibrationSaver::set_ground(const EstimatorConfig& estimator_cfg) { ground_ = ground_fingerprint(estimator_cfg); }

void CalibrationSaver::maybe_save(Timestamp now) {
  if (!cfg_.persist.enabled || now < next_) return;
  while (next_ <= now) next_ += cfg_.persist.interval;
  save_now();
}

void CalibrationSaver::save_now() {
  const EstimatorSnapshot snap = snapshot_.load();
  if (snap.cycles == 0) return;  // nothing computed yet: keep the file as it is
  PersistentState st;
  st.calibration = snap.calibration;
  st.lambda = quat_wxyz(snap.lambda[0], snap.lambda[1], snap.lambda[2], snap.lambda[3]);
  const Status saved = save_state_atomic(cfg_.persist.path, st, ground_);
  last_failed_ = !saved;
  if (saved) {
    ++saves_;
  } else if (failures_++ < 5) {
    std::fprintf(stderr, "orientd: warning: calibration not saved: %s\n", saved.message().c_str());
  }
}

}  // namespace orientd
