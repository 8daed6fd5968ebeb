// What the daemon's threads share while they run: the rings between them, the counters and
// histograms, each thread's health, the stop flags. Allocated once at start-up, never resized.
// Each field's writer is named; the rings' overflow policies are stated where each is pushed.
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <memory>

#include "daemon/rt/can_socket_handoff.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/rt/runtime_histograms.hpp"
#include "io/unique_fd.hpp"

namespace orientd {

struct RuntimeShared {
  std::atomic<bool> stop{false};         // supervisor (or the output thread at the end)
  std::atomic<bool> go{false};           // supervisor, once set-up is done
  std::atomic<bool> abort_start{false};  // supervisor, when set-up refuses
  std::atomic<bool> output_done{false};  // output thread
  io::UniqueFd stop_fd{eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)};  // wakes threads blocked in poll

  RuntimeCounters counters;
  RuntimeHistograms hist;
  ThreadHealth acq_health, trk_health, out_health;
  SnapshotSlot snapshot;  // output → supervisor, latest value

  std::unique_ptr<GyroRing> gyro_ring = std::make_unique<GyroRing>();
  std::unique_ptr<TrackerRing> tracker_ring = std::make_unique<TrackerRing>();
  std::unique_ptr<OutputRing> output_ring = std::make_unique<OutputRing>();
  std::unique_ptr<FrameRing> frame_ring = std::make_unique<FrameRing>();
  std::unique_ptr<RecordGyroRing> record_gyro = std::make_unique<RecordGyroRing>();
  std::unique_ptr<RecordTrackerRing> record_trackers = std::make_unique<RecordTrackerRing>();
  std::unique_ptr<ControlRing> control_ring = std::make_unique<ControlRing>();
  TimeSyncSlot time_sync;               // supervisor → output, trackers: the flight computer's clock
  TrackerLinkState tracker_link_state;  // trackers → supervisor
  CanSocketHandoff can_handoff;         // re-opened output sockets, supervisor → output thread

  // Sets `stop` and wakes every thread blocked on stop_fd.
  void request_stop() noexcept {
    stop.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    // The eventfd counter cannot overflow with one write; nothing else can fail here.
    if (stop_fd.valid()) (void)!write(stop_fd.get(), &one, sizeof one);
  }
};

}  // namespace orientd
