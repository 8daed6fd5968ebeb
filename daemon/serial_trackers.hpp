// io.trackers = "serial": both star trackers on their own serial lines, speaking the framed
// protocol of docs/tracker-protocol.md. Runs on the tracker thread: reads what each line has
// (never blocks), parses it, and hands out one TrackerSample per valid frame. Every byte or frame
// thrown away is counted in the runtime counters; a line that fails (read error, hang-up) is
// counted once and left out of the poll set, and the estimator carries on with the other one.
#pragma once

#include <array>

#include "daemon/runtime_counters.hpp"
#include "daemon/sources.hpp"
#include "io/serial_port.hpp"
#include "io/tracker_protocol.hpp"

namespace orientd {

class SerialTrackerSource final : public TrackerSource {
 public:
  // `ports[i]` carries tracker i + 1 (a port not opened is skipped). The exposure time is the
  // arrival time minus `delivery_delay` (trackers.delivery_delay_s).
  SerialTrackerSource(io::SerialPort* ports[2], Duration delivery_delay, RuntimeCounters& counters);
  int fds(int* out, int max) const override;
  Timestamp next_due() const override;
  bool take(Timestamp now, TrackerSample& out) override;

 private:
  struct Link {
    io::SerialPort* port = nullptr;
    io::TrackerStreamParser parser;
    io::TrackerStreamParser::Counters published{};  // parser counters already added to the runtime counters
    bool alive = false;
    int last_sequence = -1;
  };
  void read_link(Link& l, int tracker, Timestamp now);

  std::array<Link, 2> links_;
  Duration delay_;
  RuntimeCounters& c_;
  // Results parsed but not yet taken (a burst of frames in one read). Fixed size: overflow is
  // counted (tracker_link_overflow), never grown.
  std::array<TrackerSample, 8> pending_{};
  std::size_t pending_head_ = 0, pending_size_ = 0;
};

}  // namespace orientd
