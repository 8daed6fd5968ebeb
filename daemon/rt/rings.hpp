// The rings between the daemon's threads. Capacities are compile-time limits, kept apart from
// the runtime config; each edge's overflow policy is written where it is pushed (runtime.cpp).
#pragma once

#include "daemon/rt/wire.hpp"
#include "io/can_frame.hpp"
#include "io/command_codec.hpp"
#include "pipeline/seqlock.hpp"
#include "pipeline/spsc_ring.hpp"

namespace orientd {

using GyroRing = SpscRing<GyroEntry, 2048>;             // acquisition → output: 2.9 s at 700 Hz, drained every 100 ms
using TrackerRing = SpscRing<TrackerEntry, 64>;         // trackers → output: 32 s of two 1 Hz trackers
using OutputRing = SpscRing<OutputWire, 256>;           // output → supervisor: 25 s of outputs
using FrameRing = SpscRing<io::CanFrame, 2048>;         // stdout sink → supervisor: 34 s of six-frame sets
using RecordGyroRing = SpscRing<GyroSample, 16384>;     // output → supervisor: inputs the estimator used
using RecordTrackerRing = SpscRing<TrackerWire, 256>;
using SnapshotSlot = Seqlock<EstimatorSnapshot>;        // output → supervisor, latest value

// A command from the flight computer, accepted by the supervisor, applied by the output thread.
struct ControlCommand {
  enum Kind : std::uint8_t { kResetCalibration, kSetLambda, kSelectMode };
  Kind kind = kResetCalibration;
  double rotvec_rad[3] = {0, 0, 0};  // kSetLambda: Λ = Λ_ground ⊗ exp(rotvec), tracker-1 frame
  io::TrackerMode mode = io::TrackerMode::kBoth;  // kSelectMode
};
using ControlRing = SpscRing<ControlCommand, 16>;       // supervisor → output

}  // namespace orientd
