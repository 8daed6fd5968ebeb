// The files a run writes, drained from the rings by the supervisor: output.csv (--out), the
// recording (--record DIR: the effective config, the inputs the estimator used, the outputs and
// the simulated truth, so `orientd replay` reproduces the run) and the stdout sink's frames as
// can-utils text.
#pragma once

#include <array>
#include <cstdio>
#include <string>

#include "daemon/rt/rings.hpp"
#include "daemon/runtime/run_types.hpp"
#include "daemon/sources/sim_sources.hpp"
#include "pipeline/status.hpp"

namespace orientd {

class Recorder {
 public:
  Recorder(const RuntimeOptions& opt, FrameRing& frames, RecordGyroRing& gyro, RecordTrackerRing& trackers)
      : opt_(opt), frames_(frames), gyro_(gyro), trackers_(trackers) {}
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Opens the files; the recording gets the effective config, with the estimator section the
  // estimator really ran with.
  Status open(const EstimatorConfig& estimator_cfg);
  // The simulated truth of the run (on the monotonic timeline) into the recording.
  void write_truth(const SimWorld& world, Timestamp t0);
  // One output, as it went out (sent_ns is remembered for its frames' text lines).
  void on_output(const OutputWire& w, const EstimatorOutput& o);
  // The frames and the recorded inputs waiting in their rings.
  void drain();
  // Closes every file; false when a write failed at any point.
  bool close();

 private:
  const RuntimeOptions& opt_;
  FrameRing& frames_;
  RecordGyroRing& gyro_;
  RecordTrackerRing& trackers_;
  std::FILE* output_csv_ = nullptr;
  std::FILE* rec_output_ = nullptr;
  std::FILE* rec_gyro_ = nullptr;
  std::FILE* rec_trackers_ = nullptr;
  std::array<std::int64_t, 256> sent_by_counter_{};  // a frame's line carries its set's send time
};

}  // namespace orientd
