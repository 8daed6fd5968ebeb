// The built-in simulated sensors (io.* = "sim"): the simulator of sim/ pre-computes the whole run
// at start-up (so nothing is generated on a real-time thread), then a timer stands in for the
// 700 Hz data-ready edge and the trackers deliver at their simulated arrival times.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "config/orientd_config.hpp"
#include "daemon/sources/sources.hpp"
#include "sim/scenario.hpp"

namespace orientd {

struct SimWorld {
  sim::ScenarioData data;  // times on the simulator's own timeline until shifted
  Timestamp t0;            // where simulator time 0 sits on the monotonic timeline
};

// Generates the scenario for `run` (plus a margin) from cfg.sim, starting from cfg.estimator.
// `cancel` (may be null) stops the generation early; the result then has data.cancelled set.
std::unique_ptr<SimWorld> make_sim_world(const OrientdConfig& cfg, Duration run, const std::atomic<bool>* cancel = nullptr);
// Where the simulated edges sit relative to the output grid: half a sample period after each
// t_j. Real data-ready edges have an arbitrary phase; edges exactly on t_j would be the worst
// case, an interrupt and a wake-up on the very instant the output thread sends.
Duration sim_edge_phase(const OrientdConfig& cfg);
// Moves every sample and truth row to start at t0 on the monotonic timeline.
void shift_sim_world(SimWorld& w, Timestamp t0);

// Edges at t0 + round(k · 1e9 / rate) ns: the same instants as the simulator's samples, never
// drifting. A late wake-up takes the pending edges at once (as a GPIO event queue would).
class TimerTrigger final : public TriggerSource {
 public:
  TimerTrigger(Timestamp t0, double rate_hz, const std::atomic<bool>& stop) : t0_(t0), rate_hz_(rate_hz), stop_(stop) {}
  Result wait(Timestamp& edge_time) override;

 private:
  Timestamp t0_;
  double rate_hz_;
  const std::atomic<bool>& stop_;
  std::int64_t k_ = 0;
};

// With the timer trigger each edge is exactly a simulated sample's instant. With a real trigger
// (io.trigger = "gpio") the edges keep their own clock: `follow_edges` hands out one simulated
// sample per edge, stamped with its edge's time, and counts the edges on the trigger's clock:
// where edges were missed (a gap of more than 1.5 nominal periods between edge times) the
// samples of those edges are lost, as a real converter's would be, so the stream stays on the
// trackers' and the truth's timeline. (Handed out strictly in order instead, a missed edge
// delayed the rest: after 2000 of them the rate sensors ran 6 s behind, and the estimator never
// saw a lost sample.)
class SimGyroSource final : public GyroSource {
 public:
  SimGyroSource(const SimWorld& w, bool follow_edges, double nominal_rate_hz)
      : world_(w), gyro_(w.data.gyro), follow_edges_(follow_edges), rate_hz_(nominal_rate_hz) {}
  bool read(Timestamp edge_time, GyroSample& out) override;

 private:
  bool take_at(Timestamp sim_t, GyroSample& out);
  const SimWorld& world_;
  const std::vector<GyroSample>& gyro_;
  bool follow_edges_;
  double rate_hz_;
  std::size_t next_ = 0;
  std::int64_t edge_index_ = -1;        // follow_edges: the simulated sample this edge converts
  std::optional<Timestamp> last_edge_;  // follow_edges: the previous edge's time
};

class SimTrackerSource final : public TrackerSource {
 public:
  explicit SimTrackerSource(const SimWorld& w) : rows_(w.data.trackers) {}
  Timestamp next_due() const override;
  bool take(Timestamp now, TrackerSample& out) override;

 private:
  const std::vector<TrackerSample>& rows_;  // in simulated arrival order
  std::size_t next_ = 0;
};

}  // namespace orientd
