// io.trackers = "can": both star trackers on a CAN bus (tracker_link.can_interface), four frames
// per result from each tracker's base ID (io/tracker_can.hpp, docs/tracker-protocol.md). Runs on
// the tracker thread: the socket's kernel filter passes only the eight tracker IDs, each read is
// bounded, and every frame or set thrown away is counted. The receive queue's overflow
// (SO_RXQ_OVFL) is counted as tracker_can_overflow.
#pragma once

#include <array>
#include <string>

#include "daemon/rt/runtime_counters.hpp"
#include "daemon/sources/sources.hpp"
#include "daemon/sources/tracker_intake.hpp"
#include "io/socketcan.hpp"
#include "io/tracker_can.hpp"
#include "pipeline/status.hpp"

namespace orientd {

class CanTrackerSource final : public TrackerSource {
 public:
  CanTrackerSource(const TrackerLinkConfig& cfg, TrackerIntake& intake, RuntimeCounters& counters);
  Status open();
  int fds(int* out, int max) const override;
  Timestamp next_due() const override;
  bool take(Timestamp now, TrackerSample& out) override;

 private:
  void read_frames(Timestamp now);
  void publish_counters();

  const TrackerLinkConfig& cfg_;
  TrackerIntake& intake_;
  RuntimeCounters& c_;
  io::CanReceiver rx_;
  bool alive_ = false;
  std::array<io::TrackerCanAssembler, 2> assemblers_;
  std::array<io::TrackerCanAssembler::Counters, 2> published_{};  // already added to the runtime counters
  std::uint32_t kernel_drops_seen_ = 0;
};

}  // namespace orientd
