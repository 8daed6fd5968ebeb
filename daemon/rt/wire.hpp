// Trivially copyable forms of what crosses a ring or a seqlock between threads (Eigen types are
// not trivially copyable, so they travel as plain arrays and are rebuilt on the other side).
#pragma once

#include <cstdint>
#include <type_traits>

#include "pipeline/calibration.hpp"
#include "pipeline/counters.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

// Acquisition → output: one gyro sample, stamped when pushed (ring transit time).
struct GyroEntry {
  GyroSample sample;
  Timestamp pushed;
};

struct TrackerWire {
  std::int64_t t_exposure_ns = 0, t_arrival_ns = 0;
  double q[4] = {1, 0, 0, 0};
  std::int32_t tracker = 0;
  bool valid = false;
};
inline TrackerWire to_wire(const TrackerSample& s) {
  const Quat& q = s.q_inertial_from_st;
  return {s.t_exposure.ns(), s.t_arrival.ns(), {q.w(), q.x(), q.y(), q.z()}, s.tracker, s.valid};
}
inline TrackerSample from_wire(const TrackerWire& w) {
  TrackerSample s;
  s.t_exposure = Timestamp::from_ns(w.t_exposure_ns);
  s.t_arrival = Timestamp::from_ns(w.t_arrival_ns);
  s.tracker = w.tracker;
  s.q_inertial_from_st = quat_wxyz(w.q[0], w.q[1], w.q[2], w.q[3]);
  s.valid = w.valid;
  return s;
}

// Tracker reader → output.
struct TrackerEntry {
  TrackerWire sample;
  Timestamp pushed;
};

// Output → supervisor: one sent output, with when it went out and what it cost.
struct OutputWire {
  std::int64_t t_ns = 0;
  double q[4] = {1, 0, 0, 0};
  double omega_rad_s[3] = {0, 0, 0};
  double sigma_attitude_rad[3] = {0, 0, 0}, sigma_rate_rad_s[3] = {0, 0, 0};
  std::int64_t epoch_age_ns = 0;
  std::uint32_t flags = 0, sequence = 0;
  std::int32_t window = 0;
  std::uint8_t source = 0;
  std::uint8_t counter = 0;
  std::int64_t sent_ns = 0;     // measured just after the sink accepted the frames
  std::int64_t compute_ns = 0;  // feeding plus prediction for this cycle
  std::int64_t wake_late_ns = 0;  // output thread wake-up − (t_j − compute_lead)
};
inline OutputWire to_wire(const EstimatorOutput& o) {
  OutputWire w;
  w.t_ns = o.t.ns();
  const Quat& q = o.q_inertial_from_body;
  w.q[0] = q.w(), w.q[1] = q.x(), w.q[2] = q.y(), w.q[3] = q.z();
  for (int i = 0; i < 3; ++i) {
    w.omega_rad_s[i] = o.omega_body_rad_s[i];
    w.sigma_attitude_rad[i] = o.sigma_attitude_rad[i];
    w.sigma_rate_rad_s[i] = o.sigma_rate_rad_s[i];
  }
  w.epoch_age_ns = o.epoch_age.ns();
  w.flags = o.flags;
  w.sequence = o.sequence;
  w.window = o.window;
  w.source = static_cast<std::uint8_t>(o.source);
  return w;
}
inline EstimatorOutput from_wire(const OutputWire& w) {
  EstimatorOutput o;
  o.t = Timestamp::from_ns(w.t_ns);
  o.q_inertial_from_body = quat_wxyz(w.q[0], w.q[1], w.q[2], w.q[3]);
  o.omega_body_rad_s = Vec3(w.omega_rad_s[0], w.omega_rad_s[1], w.omega_rad_s[2]);
  o.sigma_attitude_rad = Vec3(w.sigma_attitude_rad[0], w.sigma_attitude_rad[1], w.sigma_attitude_rad[2]);
  o.sigma_rate_rad_s = Vec3(w.sigma_rate_rad_s[0], w.sigma_rate_rad_s[1], w.sigma_rate_rad_s[2]);
  o.epoch_age = Duration::from_ns(w.epoch_age_ns);
  o.flags = w.flags;
  o.sequence = w.sequence;
  o.window = w.window;
  o.source = static_cast<OutputSource>(w.source);
  return o;
}

// Output → supervisor, latest value: the estimator's state for status and persistence.
struct EstimatorSnapshot {
  EstimatorCounters counters{};
  CalibrationState calibration{};
  double lambda[4] = {1, 0, 0, 0};
  double tracker_slow_sigma_arcsec = -1.0;  // measured from the pairs; negative: not yet
  OutputWire last{};
  std::uint64_t cycles = 0;
  std::uint8_t tracker_mode = 0;  // io::TrackerMode in effect (command 0x04)
};

static_assert(std::is_trivially_copyable_v<GyroEntry>);
static_assert(std::is_trivially_copyable_v<TrackerEntry>);
static_assert(std::is_trivially_copyable_v<OutputWire>);
static_assert(std::is_trivially_copyable_v<EstimatorSnapshot>);

}  // namespace orientd
