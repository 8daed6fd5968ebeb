#include "daemon/sources/tracker_intake.hpp"

#include "pipeline/contract.hpp"

namespace orientd {

bool TrackerIntake::exposure_time(const io::TrackerMessage& m, unsigned time_bits, Timestamp now, Timestamp& out) const noexcept {
  if (time_ == TrackerTimeSource::kArrival) {
    out = now - delay_;
    return true;
  }
  if (!sync_.synced.load(std::memory_order_acquire)) return false;
  const auto offset = static_cast<std::uint64_t>(sync_.fc_minus_daemon_ns.load(std::memory_order_relaxed));
  // Unsigned arithmetic throughout: a hostile time field wraps, it never overflows a signed
  // value; the estimator rejects an exposure that lands far from the arrival (counted there).
  const std::uint64_t fc_now = static_cast<std::uint64_t>(now.ns()) + offset;
  std::uint64_t fc_exposure = m.t_exposure_tracker_ns;
  if (time_bits < 64) {
    const std::uint64_t lap = std::uint64_t{1} << time_bits, mask = lap - 1;
    std::uint64_t ahead = (m.t_exposure_tracker_ns - fc_now) & mask;  // field - now, mod lap
    fc_exposure = ahead < lap / 2 ? fc_now + ahead : fc_now - (lap - ahead);
  }
  out = Timestamp::from_ns(static_cast<std::int64_t>(fc_exposure - offset));
  return true;
}

void TrackerIntake::accept(int link_tracker, const io::TrackerMessage& m, unsigned time_bits, Timestamp now) noexcept {
  // The link's own side (its wiring), not the message's: the message is checked below.
  ORIENTD_EXPECT(link_tracker == 1 || link_tracker == 2, "TrackerIntake::accept: a link belongs to tracker 1 or 2");
  ORIENTD_EXPECT(time_bits >= 1 && time_bits <= 64, "TrackerIntake::accept: a time field of 1-64 bits");
  if (m.tracker_id != link_tracker) {
    bump(c_.tracker_id_mismatch);  // a result of the other tracker on this link: wiring or config
    return;
  }
  int& last = last_sequence_[static_cast<std::size_t>(link_tracker - 1)];
  if (last >= 0 && m.sequence != static_cast<std::uint8_t>(last + 1)) bump(c_.tracker_sequence_gaps);
  last = m.sequence;
  Timestamp exposure;
  if (!exposure_time(m, time_bits, now, exposure)) {
    bump(c_.tracker_time_unsynced);
    return;
  }
  if (size_ == pending_.size()) {
    bump(c_.tracker_link_overflow);
    return;
  }
  TrackerSample& s = pending_[(head_ + size_++) % pending_.size()];
  s.tracker = link_tracker;
  s.t_arrival = now;
  s.t_exposure = exposure;
  s.q_inertial_from_st = Quat(m.q[0], m.q[1], m.q[2], m.q[3]);
  s.valid = (m.status & io::kTrackerStatusValid) != 0;
}

bool TrackerIntake::take(TrackerSample& out) noexcept {
  ORIENTD_EXPECT(size_ <= pending_.size() && head_ < pending_.size(), "TrackerIntake: queue indices in range");
  if (size_ == 0) return false;
  out = pending_[head_];
  head_ = (head_ + 1) % pending_.size();
  --size_;
  return true;
}

}  // namespace orientd
