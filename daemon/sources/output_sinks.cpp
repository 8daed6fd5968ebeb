#include "daemon/sources/output_sinks.hpp"

namespace orientd {

bool FrameRingSink::send(const io::OutputFrames& f) noexcept {
  for (std::size_t i = 0; i < f.count; ++i)
    if (!ring_.try_push(f.frames[i])) bump(drops_);
  return true;
}

bool CanSink::send(const io::OutputFrames& f) noexcept {
  if (const int fresh = handoff_.fresh.exchange(-1, std::memory_order_acq_rel); fresh >= 0)
    handoff_.retired.store(sock_.exchange(fresh), std::memory_order_release);
  bool all = true;
  for (std::size_t i = 0; i < f.count; ++i) {
    const auto r = sock_.write(f.frames[i]);
    if (r == io::CanSocket::Write::kOk) continue;
    all = false;
    bump(r == io::CanSocket::Write::kQueueFull ? c_.can_queue_full : c_.can_write_errors);
  }
  return all;
}

}  // namespace orientd
