// Where the output thread's sets go (io.output): the stdout sink (frames through a ring to
// the supervisor, which prints them), SocketCAN, or nowhere. send() never blocks.
#pragma once

#include <atomic>
#include <cstdint>

#include "daemon/rt/can_socket_handoff.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/sources/sources.hpp"
#include "io/socketcan.hpp"

namespace orientd {

// Edge policy: drop newest and count (frame_ring_drops); a lost text line never delays the
// output thread.
class FrameRingSink final : public OutputSink {
 public:
  FrameRingSink(FrameRing& ring, std::atomic<std::uint64_t>& drops) : ring_(ring), drops_(drops) {}
  bool send(const io::OutputFrames& f) noexcept override;

 private:
  FrameRing& ring_;
  std::atomic<std::uint64_t>& drops_;
};

// Each frame written once, non-blocking; a full queue or an error is counted and the rest of the
// set is still tried (a receiver drops an incomplete set by its counter and CRC). A socket
// the supervisor re-opened after the interface failed is adopted here (daemon/services/can_reopen.hpp).
class CanSink final : public OutputSink {
 public:
  CanSink(io::CanSocket& sock, CanSocketHandoff& handoff, RuntimeCounters& c) : sock_(sock), handoff_(handoff), c_(c) {}
  bool send(const io::OutputFrames& f) noexcept override;

 private:
  io::CanSocket& sock_;
  CanSocketHandoff& handoff_;
  RuntimeCounters& c_;
};

class NullSink final : public OutputSink {
 public:
  bool send(const io::OutputFrames&) noexcept override { return true; }
};

}  // namespace orientd
