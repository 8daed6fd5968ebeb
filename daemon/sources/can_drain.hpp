// One drain of a CAN receiver, shared by the CAN inputs (commands, time sync) and the CAN tracker
// link: at most `max_frames` reads, so a flood cannot hold the calling thread; each data frame
// placed on the daemon's timeline at its kernel receive time (daemon/rt/clock.hpp); error frames
// handed over as they are; a read error ends the drain. The kernel's drop count (SO_RXQ_OVFL) is
// cumulative per socket: the drain returns what it grew by since `drops_seen`, and moves
// `drops_seen` on (a re-opened socket counts from zero: the caller resets it).
#pragma once

#include <cstdint>

#include "daemon/rt/clock.hpp"
#include "io/socketcan.hpp"

namespace orientd {

struct CanDrain {
  bool read_error = false;
  std::uint32_t new_kernel_drops = 0;
};

// on_frame(const io::CanFrame&, ReceiveTime); on_error_frame(const io::CanFrame&, std::uint32_t error_class).
template <class OnFrame, class OnErrorFrame>
CanDrain drain_can(io::CanReceiver& rx, std::uint32_t& drops_seen, int max_frames, Timestamp now, OnFrame&& on_frame,
                   OnErrorFrame&& on_error_frame) {
  CanDrain d;
  io::CanFrame f;
  std::uint32_t error_class = 0, drops = drops_seen;
  std::int64_t rx_realtime_ns = 0;
  const std::int64_t realtime_minus_mono = realtime_minus_monotonic_ns();  // vDSO clock reads: no syscall
  for (int i = 0; i < max_frames; ++i) {
    const auto r = rx.read(f, error_class, drops, rx_realtime_ns);
    if (r == io::CanReceiver::Read::kNone) break;
    if (r == io::CanReceiver::Read::kError) {
      d.read_error = true;
      break;
    }
    if (r == io::CanReceiver::Read::kErrorFrame) on_error_frame(f, error_class);
    else on_frame(f, place_received(rx_realtime_ns, realtime_minus_mono, now));
  }
  d.new_kernel_drops = drops - drops_seen;
  drops_seen = drops;
  return d;
}

}  // namespace orientd
