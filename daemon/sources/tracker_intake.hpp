// What every real tracker link (serial, CAN) does with a decoded result, on the tracker thread:
// check it came from the tracker the link belongs to, count sequence gaps, put its exposure time
// on the daemon's timeline (tracker_link.time), and queue it until the thread takes it.
//   "arrival": exposure = arrival - tracker_link.delivery_delay_s.
//   "fc_time": the result's time field is the flight computer's clock in ns (the trackers are
//     synchronised to onboard time); exposure = field - (FC - daemon) from the last time sync.
//     The field may be truncated (56 bits on CAN): it is taken at the lap nearest to "now" on the
//     flight computer's clock. Before the first time sync a result cannot be placed: it is
//     dropped and counted (tracker_time_unsynced).
// No allocation, no blocking: a fixed queue whose overflow is counted.
#pragma once

#include <array>
#include <cstddef>

#include "config/orientd_config.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "io/tracker_protocol.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

class TrackerIntake {
 public:
  TrackerIntake(const TrackerLinkConfig& cfg, const TimeSyncSlot& sync, RuntimeCounters& counters)
      : time_(cfg.time), delay_(cfg.delivery_delay), sync_(sync), c_(counters) {}

  // A result read from tracker `link_tracker`'s link (1|2) at `now`; `time_bits` is the width
  // of the link's time field (64 serial, 56 CAN).
  void accept(int link_tracker, const io::TrackerMessage& m, unsigned time_bits, Timestamp now) noexcept;
  bool take(TrackerSample& out) noexcept;
  bool empty() const { return size_ == 0; }

 private:
  bool exposure_time(const io::TrackerMessage& m, unsigned time_bits, Timestamp now, Timestamp& out) const noexcept;

  TrackerTimeSource time_;
  Duration delay_;
  const TimeSyncSlot& sync_;
  RuntimeCounters& c_;
  std::array<int, 2> last_sequence_{-1, -1};
  // Results read but not yet taken (a burst in one read). Fixed size, never grown.
  std::array<TrackerSample, 8> pending_{};
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace orientd
