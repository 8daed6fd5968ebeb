#include "daemon/sources/sim_sources.hpp"

#include <cmath>
#include <limits>

#include "daemon/rt/clock.hpp"

namespace orientd {

std::unique_ptr<SimWorld> make_sim_world(const OrientdConfig& cfg, Duration run, const std::atomic<bool>* cancel) {
  sim::ScenarioSpec spec;
  spec.motion = to_string(cfg.sim.motion);
  spec.seed = static_cast<std::uint64_t>(cfg.sim.seed);
  spec.max_rate_deg_s = cfg.sim.max_rate_deg_s;
  spec.slew_start_s = cfg.sim.slew_start_s;
  spec.outlier_probability = cfg.sim.outlier_probability;
  // Behind a real trigger the edges the daemon misses are the lost samples (SimGyroSource);
  // the simulator's own missing edges would only add read failures that no converter makes.
  if (cfg.io.trigger == TriggerKind::kGpio) spec.gyro_missing_probability = 0.0;
  spec.duration_s = run.to_seconds() + 2.0;  // covers the last cycle's inputs and a late stop
  spec.base_config = cfg.estimator;
  spec.feed = feed_rule(cfg);
  spec.cancel = cancel;
  // Sim time 0 sits half a sample period after an output instant (sim_edge_phase), so truth
  // rows on the output grid are at k·period − half a sample period of sim time.
  const std::int64_t period_ns = Duration::from_seconds(1.0 / cfg.output.rate_hz).ns();
  spec.truth_offset_s = static_cast<double>(period_ns - sim_edge_phase(cfg).ns()) * 1e-9;
  auto w = std::make_unique<SimWorld>();
  w->data = sim::generate(spec);
  return w;
}

Duration sim_edge_phase(const OrientdConfig& cfg) {
  return Duration::from_ns(std::llround(0.5e9 / cfg.estimator.gyro.nominal_rate_hz));
}

void shift_sim_world(SimWorld& w, Timestamp t0) {
  const Duration d = t0 - w.t0;
  for (auto& g : w.data.gyro) g.t += d;
  for (auto& t : w.data.trackers) t.t_exposure += d, t.t_arrival += d;
  for (auto& t : w.data.truth) t.t += d;
  for (auto& p : w.data.phases) p.start += d, p.end += d;
  w.t0 = t0;
}

TriggerSource::Result TimerTrigger::wait(Timestamp& edge_time) {
  const auto offset_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(k_) * 1e9 / rate_hz_));
  const Timestamp edge = t0_ + Duration::from_ns(offset_ns);
  sleep_until(edge);
  if (stop_.load(std::memory_order_acquire)) return Result::kStop;
  edge_time = edge;
  ++k_;
  return Result::kEdge;
}

bool SimGyroSource::read(Timestamp edge_time, GyroSample& out) {
  if (!follow_edges_) return take_at(edge_time, out);
  std::int64_t step = 1;  // edges since the previous one, on the trigger's clock
  if (last_edge_) {
    const double periods = (edge_time - *last_edge_).to_seconds() * rate_hz_;
    if (periods > 1.5) step = std::llround(periods);
  }
  last_edge_ = edge_time;
  edge_index_ += step;
  const Timestamp sim_t = world_.t0 + Duration::from_ns(std::llround(static_cast<double>(edge_index_) * 1e9 / rate_hz_));
  if (!take_at(sim_t, out)) return false;
  out.t = edge_time;
  return true;
}

// The simulated sample stamped sim_t, skipping those before it (lost edges); none if the
// simulator lost that one itself.
bool SimGyroSource::take_at(Timestamp sim_t, GyroSample& out) {
  while (next_ < gyro_.size() && gyro_[next_].t < sim_t) ++next_;
  if (next_ >= gyro_.size() || gyro_[next_].t != sim_t) return false;
  out = gyro_[next_++];
  return true;
}

Timestamp SimTrackerSource::next_due() const {
  if (next_ >= rows_.size()) return Timestamp::from_ns(std::numeric_limits<std::int64_t>::max());
  return rows_[next_].t_arrival;
}

bool SimTrackerSource::take(Timestamp now, TrackerSample& out) {
  if (next_ >= rows_.size() || rows_[next_].t_arrival > now) return false;
  out = rows_[next_++];
  out.t_arrival = now;  // stamped when read, as a real link would be
  return true;
}

}  // namespace orientd
