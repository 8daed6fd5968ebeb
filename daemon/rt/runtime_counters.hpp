// The runtime's own losses and health, counted where they happen. Each counter has exactly one
// writing thread (named in the list); the supervisor reads them all while they run. Single-writer
// counters are relaxed load + store, not read-modify-write: no locked instruction on the
// real-time path, and no data race.
#pragma once

#include <atomic>
#include <cstdint>

#include "pipeline/time.hpp"

namespace orientd {

#define ORIENTD_RUNTIME_COUNTERS(X)                                                           \
  /* acquisition thread */                                                                    \
  X(gyro_edges)          /* trigger edges handled */                                          \
  X(trigger_gaps)        /* an edge later than 1.5 periods after the previous one */          \
  X(missed_edges)        /* edges estimated lost in those gaps */                             \
  X(trigger_timeouts)    /* no edge within the trigger timeout (fault) */                     \
  X(trigger_errors)      /* the trigger source failed (GPIO read or poll error) */            \
  X(gyro_read_failures)  /* the sample source had nothing for an edge */                      \
  X(gyro_ring_drops)     /* acquisition → output ring full: newest sample dropped */          \
  /* tracker thread */                                                                        \
  X(tracker_samples)     /* tracker results read */                                           \
  X(tracker_ring_drops)  /* tracker → output ring full: newest dropped */                     \
  X(tracker_bytes)       /* bytes read from the tracker serial lines */                       \
  X(tracker_bytes_skipped) /* bytes outside any frame (noise, lost sync) */                   \
  X(tracker_bad_frames)  /* frames with a bad length, CRC or content */                       \
  X(tracker_id_mismatch) /* a valid frame from the other tracker's id on a line */            \
  X(tracker_sequence_gaps) /* a tracker's sequence number skipped (results lost) */           \
  X(tracker_link_overflow) /* more results in one read than the source holds: dropped */      \
  X(tracker_link_errors) /* a tracker line failed (read error, hang-up); left out */          \
  X(tracker_can_frames)  /* frames read on the tracker CAN link (io.trackers = "can") */      \
  X(tracker_incomplete_sets) /* CAN: a result's four frames did not all arrive */             \
  X(tracker_can_overflow) /* CAN: frames the kernel dropped on the tracker socket's queue */  \
  X(tracker_time_unsynced) /* tracker_link.time = "fc_time" before any time sync: dropped */  \
  /* output thread */                                                                         \
  X(output_cycles)       /* output sets sent */                                               \
  X(deadline_misses)     /* sent later than run.send_deadline_s after t_j */                  \
  X(missed_ticks)        /* sent later than half a period after t_j (the slot is lost) */     \
  X(compute_overruns)    /* the estimate for t_j was not ready at t_j */                      \
  X(late_inputs)         /* inputs stamped before a cycle's cutoff that came after it */      \
  X(sink_failures)       /* the output sink refused frames */                                 \
  X(can_queue_full)      /* SocketCAN: ENOBUFS/EAGAIN, frame not sent (never waited for) */   \
  X(can_write_errors)    /* SocketCAN: other write errors (interface down, bus-off) */        \
  X(output_ring_drops)   /* output → supervisor ring full (output.csv / status incomplete) */ \
  X(frame_ring_drops)    /* stdout sink: frame ring full (frame lines lost, not the output) */ \
  X(record_drops)        /* recording rings full: the recording is incomplete */          \
  X(commands_applied)    /* flight-computer commands applied to the estimator */              \
  X(commands_refused)    /* ... refused by the estimator (invalid Λ, calibration) */          \
  X(tracker_mode_dropped) /* tracker results left out by the selected mode (command 0x04) */  \
  /* supervisor thread: CAN inputs (daemon/services/can_inputs) */                                   \
  X(can_rx_frames)       /* frames received (own output sets excluded) */                     \
  X(can_rx_other_ids)    /* frames on IDs that are neither commands nor time sync */          \
  X(can_rx_bad_frames)   /* command / time-sync IDs with a bad length, CRC or content */      \
  X(can_rx_stale_counter) /* valid frames with a repeated or old counter */                   \
  X(commands_accepted)   /* valid, fresh command frames */                                    \
  X(command_sequence_errors) /* a set-Λ Z half without its X/Y half just before it */         \
  X(time_syncs)          /* valid, fresh time-sync frames */                                  \
  X(time_sync_untimed)   /* time syncs not applied: no usable kernel receive time */        \
  X(control_ring_drops)  /* supervisor → output command ring full */                        \
  X(can_error_frames)    /* CAN error frames (controller, protocol, bus errors) */            \
  X(can_bus_off)         /* error frames reporting bus-off */                                 \
  X(can_error_passive)   /* changes into error-passive reported by error frames */          \
  X(can_reopens)         /* CAN sockets re-opened after their interface failed */           \
  X(can_reopen_failures) /* re-open attempts that could not open the interface */           \
  X(can_rx_overflow)     /* frames the kernel dropped on a full receive queue (SO_RXQ_OVFL) */ \
  X(can_rx_errors)       /* receive socket errors */                                         \
  X(hk_sets_sent)        /* 1 Hz housekeeping sets sent on CAN */                             \
  X(hk_send_failures)    /* housekeeping frames refused by the socket (queue full, error) */ \
  /* supervisor thread: the status socket (daemon/services/status_socket) */                         \
  X(status_clients_dropped) /* status clients closed unanswered: too slow, or a newer one needed the slot */

struct RuntimeCounterValues {
#define ORIENTD_RC_FIELD(name) std::uint64_t name = 0;
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_FIELD)
#undef ORIENTD_RC_FIELD
};

struct RuntimeCounters {
#define ORIENTD_RC_ATOMIC(name) std::atomic<std::uint64_t> name{0};
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_ATOMIC)
#undef ORIENTD_RC_ATOMIC

  RuntimeCounterValues load() const {
    RuntimeCounterValues v;
#define ORIENTD_RC_LOAD(name) v.name = name.load(std::memory_order_relaxed);
    ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_LOAD)
#undef ORIENTD_RC_LOAD
    return v;
  }
};

// Single-writer increment and maximum.
inline void bump(std::atomic<std::uint64_t>& c, std::uint64_t by = 1) noexcept {
  c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}
inline void raise_to(std::atomic<std::int64_t>& m, std::int64_t v) noexcept {
  if (v > m.load(std::memory_order_relaxed)) m.store(v, std::memory_order_relaxed);
}

// The flight computer's clock minus the daemon's (CLOCK_MONOTONIC), from time sync. Written by
// the supervisor (daemon/services/can_inputs), read by the output thread for the CAN time tag.
struct TimeSyncSlot {
  std::atomic<bool> synced{false};
  std::atomic<std::int64_t> fc_minus_daemon_ns{0};
};

// What the tracker thread last heard from each tracker (written there, read by the supervisor for
// the status and the housekeeping frames).
struct TrackerLinkState {
  std::atomic<std::int64_t> last_arrival_ns[2] = {0, 0};  // 0: never
  std::atomic<bool> last_valid[2] = {false, false};       // the tracker's own flag on that result
};

// Liveness of one real-time thread.
struct ThreadHealth {
  std::atomic<std::int64_t> heartbeat_ns{0};   // monotonic time of the last loop pass
  std::atomic<std::int64_t> worst_cycle_ns{0}; // longest loop body (wake-up to sleep)
  std::atomic<bool> running{false};
  std::atomic<bool> fault{false};              // the thread runs but its input is lost (trigger lost)
};

// One loop pass done at `now`, its body `cycle` long.
inline void heartbeat(ThreadHealth& h, Timestamp now, Duration cycle) noexcept {
  h.heartbeat_ns.store(now.ns(), std::memory_order_relaxed);
  raise_to(h.worst_cycle_ns, cycle.ns());
}

}  // namespace orientd
