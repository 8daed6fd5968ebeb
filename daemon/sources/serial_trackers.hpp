// io.trackers = "serial": both star trackers on their own serial lines, speaking the framed
// protocol of docs/tracker-protocol.md. Runs on the tracker thread: reads what each line has
// (never blocks), parses it, and hands out one TrackerSample per valid frame. Every byte or frame
// thrown away is counted in the runtime counters; a line that fails (read error, hang-up) is
// counted once and left out of the poll set, and the estimator carries on with the other one.
#pragma once

#include <array>

#include "daemon/rt/runtime_counters.hpp"
#include "daemon/sources/sources.hpp"
#include "daemon/sources/tracker_intake.hpp"
#include "io/serial_port.hpp"
#include "io/tracker_protocol.hpp"

namespace orientd {

class SerialTrackerSource final : public TrackerSource {
 public:
  // `ports[i]` carries tracker i + 1 (a port not opened is skipped); `intake` places and
  // queues the results.
  SerialTrackerSource(io::SerialPort* ports[2], TrackerIntake& intake, RuntimeCounters& counters);
  int fds(int* out, int max) const override;
  Timestamp next_due() const override;
  bool take(Timestamp now, TrackerSample& out) override;

 private:
  struct Link {
    io::SerialPort* port = nullptr;
    io::TrackerStreamParser parser;
    io::TrackerStreamParser::Counters published{};  // parser counters already added to the runtime counters
    bool alive = false;
  };
  void read_link(Link& l, int tracker, Timestamp now);

  std::array<Link, 2> links_;
  TrackerIntake& intake_;
  RuntimeCounters& c_;
};

}  // namespace orientd
