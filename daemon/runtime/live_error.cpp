#include "daemon/runtime/live_error.hpp"

#include <cmath>

namespace orientd {

void LiveError::set_world(const SimWorld* world, Timestamp t0, double output_rate_hz, Duration run) {
  world_ = world;
  period_ns_ = Duration::from_seconds(1.0 / output_rate_hz).ns();
  if (world_) phases_ = PhaseTable(world_->data.phases, t0, run);
}

void LiveError::add(const EstimatorOutput& o) {
  if (!world_ || o.source == OutputSource::kNone || world_->data.truth.empty()) return;
  // Truth rows sit on the output grid from t0: index by time, check the time matches exactly.
  const auto& truth = world_->data.truth;
  const std::int64_t k = (o.t - truth.front().t).ns() / period_ns_;
  if (k < 0 || static_cast<std::size_t>(k) >= truth.size() || truth[static_cast<std::size_t>(k)].t != o.t) return;
  const auto& tr = truth[static_cast<std::size_t>(k)];
  const Vec3 att = log_rotvec(tr.q_inertial_from_body.conjugate() * o.q_inertial_from_body) / kRadPerArcsec;
  const Vec3 rate_axes = (o.omega_body_rad_s - tr.omega_body_rad_s) / kRadPerArcsec;
  const double rate = rate_axes.norm();
  phases_.add(o.t, att, rate_axes);
  for (Sums* e : {&interval_, &total_}) {
    e->att_sq += att.cwiseProduct(att);
    e->rate_sq += rate * rate;
    ++e->n;
  }
}

void LiveError::fill(RunResult& r) const {
  if (total_.n > 0) {
    r.att_rms_arcsec = (total_.att_sq / static_cast<double>(total_.n)).cwiseSqrt();
    r.rate_rms_arcsec_s = std::sqrt(total_.rate_sq / static_cast<double>(total_.n));
  }
  r.truth_compared = total_.n;
  r.phase_table = phases_.render();
}

}  // namespace orientd
