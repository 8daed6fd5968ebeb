#include "daemon/sources/can_trackers.hpp"

#include <limits>

#include "daemon/sources/can_drain.hpp"

namespace orientd {

CanTrackerSource::CanTrackerSource(const TrackerLinkConfig& cfg, TrackerIntake& intake, RuntimeCounters& counters)
    : cfg_(cfg),
      intake_(intake),
      c_(counters),
      assemblers_{io::TrackerCanAssembler(static_cast<std::uint32_t>(cfg.can_id1)),
                  io::TrackerCanAssembler(static_cast<std::uint32_t>(cfg.can_id2))} {}

Status CanTrackerSource::open() {
  std::array<std::uint32_t, 2 * io::kTrackerCanFrames> ids{};
  for (std::size_t i = 0; i < io::kTrackerCanFrames; ++i) {
    ids[i] = static_cast<std::uint32_t>(cfg_.can_id1) + static_cast<std::uint32_t>(i);
    ids[io::kTrackerCanFrames + i] = static_cast<std::uint32_t>(cfg_.can_id2) + static_cast<std::uint32_t>(i);
  }
  Status s = rx_.open(cfg_.can_interface, ids);
  alive_ = s.ok();
  return s;
}

int CanTrackerSource::fds(int* out, int max) const {
  if (!alive_ || max < 1) return 0;
  out[0] = rx_.fd();
  return 1;
}

Timestamp CanTrackerSource::next_due() const {
  return Timestamp::from_ns(std::numeric_limits<std::int64_t>::max());  // event driven
}

void CanTrackerSource::read_frames(Timestamp now) {
  // Bounded: 64 frames are 16 results, far beyond two trackers at 1 Hz; a flood on the tracker
  // IDs is read on the next passes while the thread keeps its heartbeat. This socket filters on the
  // tracker IDs and asks for no error frames.
  const CanDrain d = drain_can(
      rx_, kernel_drops_seen_, 64, now,
      [&](const io::CanFrame& f, ReceiveTime rx) {
        bump(c_.tracker_can_frames);
        io::TrackerMessage m;
        // A result arrives with its last frame, at that frame's kernel receive time.
        for (int t = 0; t < 2; ++t)
          if (assemblers_[static_cast<std::size_t>(t)].push(f, m)) intake_.accept(t + 1, m, io::kTrackerCanTimeBits, rx.t);
      },
      [](const io::CanFrame&, std::uint32_t) {});
  if (d.read_error) {
    bump(c_.tracker_link_errors);
    alive_ = false;  // e.g. the interface went away: left out of the poll set, counted once
  }
  if (d.new_kernel_drops != 0) bump(c_.tracker_can_overflow, d.new_kernel_drops);
  publish_counters();
}

void CanTrackerSource::publish_counters() {
  for (std::size_t t = 0; t < 2; ++t) {
    const auto& now = assemblers_[t].counters();
    auto& was = published_[t];
    bump(c_.tracker_bad_frames, (now.bad_length + now.bad_crc + now.bad_content) - (was.bad_length + was.bad_crc + was.bad_content));
    bump(c_.tracker_incomplete_sets, now.incomplete - was.incomplete);
    was = now;
  }
}

bool CanTrackerSource::take(Timestamp now, TrackerSample& out) {
  if (intake_.empty() && alive_) read_frames(now);
  return intake_.take(out);
}

}  // namespace orientd
