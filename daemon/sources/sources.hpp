// What the real-time threads read from and write to, each behind a small interface so the
// runtime chooses by config (io.*): the built-in simulator now, GPIO / SPI ADC / serial / CAN
// hardware beside it.
#pragma once

#include <atomic>
#include <cstdint>

#include "io/output_codec.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

// Wakes the acquisition thread once per sample (a data-ready edge).
class TriggerSource {
 public:
  enum class Result { kEdge, kTimeout, kError, kStop };
  virtual ~TriggerSource() = default;
  // Blocks until the next edge and gives its time (the sample time). kTimeout: no edge within
  // the source's timeout (a fault, counted); kError: the source failed (counted; the caller
  // backs off before it waits again); kStop: shutdown was requested.
  virtual Result wait(Timestamp& edge_time) = 0;
};

// Reads the three rate-sensor channels for one edge.
class GyroSource {
 public:
  virtual ~GyroSource() = default;
  virtual bool read(Timestamp edge_time, GyroSample& out) = 0;
};

// Both star trackers. The tracker thread waits on fds() (or until next_due()) and then takes
// every result that is there.
class TrackerSource {
 public:
  static constexpr int kMaxFds = 4;
  virtual ~TrackerSource() = default;
  // Up to `max` descriptors readable when results may be waiting; returns how many (0: none).
  virtual int fds(int* out, int max) const {
    (void)out, (void)max;
    return 0;
  }
  virtual Timestamp next_due() const = 0; // look again at this time even without fd activity
  // One result available at `now`, with t_arrival stamped; false when there is none.
  virtual bool take(Timestamp now, TrackerSample& out) = 0;
};

// Where an output set goes. send() must not block: it returns false (counted) when the frames
// could not be handed over.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual bool send(const io::OutputFrames& frames) noexcept = 0;
};

}  // namespace orientd
