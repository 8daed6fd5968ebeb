// persist.enabled: the estimator's calibration (k, b, Λ) saved to persist.path every
// persist.interval_s and once more at the end, atomically (services/state_file.hpp), tagged
// with the ground values it belongs to. A failed save is a warning (the first 5) and a health
// bit in the CAN housekeeping set, never a stop.
#pragma once

#include <cstdint>

#include "config/orientd_config.hpp"
#include "daemon/rt/rings.hpp"

namespace orientd {

class CalibrationSaver {
 public:
  // `cfg` is read at each pass: SIGHUP may change persist.interval_s.
  CalibrationSaver(const OrientdConfig& cfg, const SnapshotSlot& snapshot) : cfg_(cfg), snapshot_(snapshot) {}
  void set_ground(const EstimatorConfig& estimator_cfg);
  void start(Timestamp t0) { next_ = t0 + cfg_.persist.interval; }
  void maybe_save(Timestamp now);
  void save_now();
  bool failing() const { return last_failed_; }
  std::uint64_t saves() const { return saves_; }
  std::uint64_t failures() const { return failures_; }

 private:
  const OrientdConfig& cfg_;
  const SnapshotSlot& snapshot_;
  std::uint32_t ground_ = 0;
  Timestamp next_;
  bool last_failed_ = false;
  std::uint64_t saves_ = 0, failures_ = 0;
};

}  // namespace orientd
