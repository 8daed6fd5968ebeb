// SocketCAN CAN_RAW, classic or FD: open an interface, write whole frames without ever blocking.
// A full transmit queue (ENOBUFS, or EAGAIN on a non-blocking socket: the default txqueuelen is
// 10 frames) is a refused frame for the caller to count, never a wait.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "io/can_frame.hpp"
#include "io/unique_fd.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

class CanSocket {
 public:
  CanSocket() = default;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Opens `ifname` (e.g. "vcan0"), FD frames enabled when `fd`. Success on success, or a failure of one line why.
  // A socket already open is closed first (a re-open after the interface failed).
  Status open(const std::string& ifname, bool fd);
  int fd() const { return fd_.get(); }
  // Gives up the descriptor without closing it (-1 after), to hand it to another socket object.
  int release() noexcept { return fd_.release(); }
  // Takes `fd` (same interface and FD setting) and returns the old descriptor, not closed: the
  // output thread adopts a re-opened socket this way and leaves the close to the supervisor.
  int exchange(int fd) noexcept { return fd_.exchange(fd); }

  enum class Write { kOk, kQueueFull, kError };
  // One frame; never blocks. kQueueFull: ENOBUFS/EAGAIN (count and go on); kError: anything else
  // (e.g. ENETDOWN when the interface is down or bus-off), with errno in last_errno().
  Write write(const CanFrame& f) noexcept;
  int last_errno() const { return last_errno_; }

 private:
  UniqueFd fd_;
  bool fd_frames_ = false;
  int last_errno_ = 0;
};

// Receiving, with the kernel's count of frames dropped on a full receive queue (SO_RXQ_OVFL)
// and the kernel's receive time of each frame (SO_TIMESTAMPNS, CLOCK_REALTIME): the moment the
// frame reached the socket, not the later moment a thread got round to reading it.
// Without an ID list (time sync and commands): every ID, plus error frames (bus-off, controller
// and protocol errors). With one (the tracker link): only those standard IDs, filtered in the
// kernel, so a flood on other IDs never wakes the reader. Non-blocking; read it when fd() is
// readable.
class CanReceiver {
 public:
  CanReceiver() = default;
  CanReceiver(const CanReceiver&) = delete;
  CanReceiver& operator=(const CanReceiver&) = delete;

  // A socket already open is closed first (a re-open after the interface failed).
  Status open(const std::string& ifname, std::span<const std::uint32_t> only_ids = {});
  int fd() const { return fd_.get(); }

  enum class Read { kFrame, kErrorFrame, kNone, kError };
  // kFrame: `out` holds it. kErrorFrame: `error_class` holds the CAN_ERR_* bits of its ID and
  // `out.data` the error's details (io/can_bus_state.hpp reads the controller state from them).
  // `kernel_drops` is the kernel's cumulative drop count, updated with every read;
  // `rx_realtime_ns` the frame's kernel receive time on CLOCK_REALTIME, 0 when it has none.
  Read read(CanFrame& out, std::uint32_t& error_class, std::uint32_t& kernel_drops, std::int64_t& rx_realtime_ns) noexcept;

 private:
  UniqueFd fd_;
};

// A valid interface name (1..15 of [A-Za-z0-9_.-]).
bool valid_ifname(const std::string& name);

}  // namespace orientd::io
