#include "daemon/sources/serial_trackers.hpp"

#include <limits>

namespace orientd {

SerialTrackerSource::SerialTrackerSource(io::SerialPort* ports[2], TrackerIntake& intake, RuntimeCounters& counters)
    : intake_(intake), c_(counters) {
  for (int i = 0; i < 2; ++i) {
    links_[static_cast<std::size_t>(i)].port = ports[i];
    links_[static_cast<std::size_t>(i)].alive = ports[i] && ports[i]->fd() >= 0;
  }
}

int SerialTrackerSource::fds(int* out, int max) const {
  int n = 0;
  for (const Link& l : links_)
    if (l.alive && n < max) out[n++] = l.port->fd();
  return n;
}

Timestamp SerialTrackerSource::next_due() const {
  // Event driven: the lines' descriptors wake the thread; nothing is due on a schedule.
  return Timestamp::from_ns(std::numeric_limits<std::int64_t>::max());
}

void SerialTrackerSource::read_link(Link& l, int tracker, Timestamp now) {
  std::uint8_t buf[256];
  for (int reads = 0; reads < 8; ++reads) {  // bounded: a babbling line cannot hold the thread
    const long n = l.port->read(buf, sizeof buf);
    if (n < 0) {
      bump(c_.tracker_link_errors);
      l.alive = false;
      break;
    }
    if (n == 0) break;
    bump(c_.tracker_bytes, static_cast<std::uint64_t>(n));
    io::TrackerMessage m;
    for (long i = 0; i < n; ++i)
      if (l.parser.push(buf[i], m)) intake_.accept(tracker, m, 64, now);
  }
  // Publish what the parser threw away since the last read (single writer: this thread).
  const auto& pc = l.parser.counters();
  bump(c_.tracker_bytes_skipped, pc.skipped_bytes - l.published.skipped_bytes);
  bump(c_.tracker_bad_frames, (pc.bad_crc + pc.bad_length + pc.bad_content) -
                                  (l.published.bad_crc + l.published.bad_length + l.published.bad_content));
  l.published = pc;
}

bool SerialTrackerSource::take(Timestamp now, TrackerSample& out) {
  if (intake_.empty())
    for (int i = 0; i < 2; ++i)
      if (links_[static_cast<std::size_t>(i)].alive) read_link(links_[static_cast<std::size_t>(i)], i + 1, now);
  return intake_.take(out);
}

}  // namespace orientd
