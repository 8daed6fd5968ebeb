// The acquisition thread's cycle: wait for the trigger's next edge, read the three rate-sensor
// channels for it and push the sample to the output thread. A lost trigger (timeout, error) is a
// fault until the next edge; a gap between edges counts the edges it missed. One cycle is one
// call of step(), so the cycle tests (tests/daemon/acquisition_cycle_test.cpp) drive it on a
// virtual clock with a scripted trigger.
#pragma once

#include "daemon/rt/cycle_clock.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "daemon/rt/runtime_histograms.hpp"
#include "daemon/sources/sources.hpp"

namespace orientd {

struct AcquisitionCycleLinks {
  TriggerSource& trigger;
  GyroSource& gyro;
  GyroRing& samples;  // → output thread
  RuntimeCounters& counters;
  RuntimeHistograms& hist;
  ThreadHealth& health;
};

class AcquisitionCycle {
 public:
  // After a trigger error the cycle waits this long before it waits on the trigger again, so a
  // failing source is not retried in a busy loop.
  static constexpr Duration kErrorBackoff = Duration::from_ms(10);

  AcquisitionCycle(Duration sample_period, const AcquisitionCycleLinks& links) : period_(sample_period), l_(links) {}

  // Waits for one edge (or a loss) and handles it; false once the trigger says stop.
  bool step(CycleClock& clock) noexcept;
  // The thread's body: cycles until the trigger says stop.
  void run(CycleClock& clock) noexcept;

 private:
  Duration period_;
  AcquisitionCycleLinks l_;
  Timestamp last_edge_;
  bool have_last_ = false;  // false after a loss: the gap across it is not counted as missed edges
};

}  // namespace orientd
