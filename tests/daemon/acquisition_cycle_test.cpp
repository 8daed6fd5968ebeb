// The acquisition thread's cycle on a virtual clock with a scripted trigger: edges pushed as
// samples, gaps counted with the edges they missed, a lost trigger as a fault, read failures
// and a full ring counted.
#include "daemon/runtime/acquisition_cycle.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <memory>

#include "tests/daemon/virtual_clock.hpp"

namespace orientd {
namespace {

using test::VirtualClock;

// Hands out a script of results; each edge wakes the thread `wake_latency` after the edge.
class ScriptedTrigger final : public TriggerSource {
 public:
  explicit ScriptedTrigger(VirtualClock& clock) : clock_(clock) {}
  struct Step {
    Result result;
    Timestamp edge;
  };
  Result wait(Timestamp& edge_time) override {
    if (script.empty()) return Result::kStop;
    const Step s = script.front();
    script.pop_front();
    edge_time = s.edge;
    if (s.result == Result::kEdge) clock_.set(s.edge + wake_latency);
    return s.result;
  }
  std::deque<Step> script;
  Duration wake_latency = Duration::from_us(20);

 private:
  VirtualClock& clock_;
};

class CountingGyro final : public GyroSource {
 public:
  bool read(Timestamp edge, GyroSample& out) override {
    out.t = edge;
    out.u = {1, 2, 3};
    return !fail;
  }
  bool fail = false;
};

constexpr Duration kPeriod = Duration::from_ns(1000000000 / 700);  // 700 Hz, rounded down

class AcquisitionCycleTest : public ::testing::Test {
 protected:
  Timestamp edge(std::int64_t k) const { return Timestamp::from_ns(k * kPeriod.ns()); }
  void edges(std::int64_t from, std::int64_t to) {
    for (std::int64_t k = from; k <= to; ++k) trigger.script.push_back({TriggerSource::Result::kEdge, edge(k)});
  }
  std::uint64_t count(const std::atomic<std::uint64_t>& a) const { return a.load(); }

  VirtualClock clock{Timestamp{}};
  ScriptedTrigger trigger{clock};
  CountingGyro gyro;
  std::unique_ptr<GyroRing> ring = std::make_unique<GyroRing>();
  RuntimeCounters counters;
  RuntimeHistograms hist;
  ThreadHealth health;
  AcquisitionCycle cycle{kPeriod, AcquisitionCycleLinks{trigger, gyro, *ring, counters, hist, health}};
};

TEST_F(AcquisitionCycleTest, EachEdgeBecomesOneSampleStampedWithItsEdge) {
  edges(1, 5);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(cycle.step(clock));
  EXPECT_FALSE(cycle.step(clock));  // the script ends: the trigger says stop
  EXPECT_EQ(count(counters.gyro_edges), 5u);
  EXPECT_EQ(count(counters.trigger_gaps), 0u);
  ASSERT_EQ(ring->size_approx(), 5u);
  GyroEntry e;
  ASSERT_TRUE(ring->try_pop(e));
  EXPECT_EQ(e.sample.t, edge(1));
  EXPECT_EQ(e.pushed, edge(1) + trigger.wake_latency);
  EXPECT_EQ(hist.trigger_wake.count(), 5u);
}

TEST_F(AcquisitionCycleTest, AGapCountsOnceWithTheEdgesItMissed) {
  edges(1, 3);
  edges(8, 9);  // edges 4..7 never came
  while (cycle.step(clock)) {
  }
  EXPECT_EQ(count(counters.trigger_gaps), 1u);
  EXPECT_EQ(count(counters.missed_edges), 4u);
  EXPECT_EQ(count(counters.gyro_edges), 5u);
}

TEST_F(AcquisitionCycleTest, ALostTriggerIsAFaultUntilTheNextEdgeAndItsGapIsNotCountedAgain) {
  edges(1, 2);
  trigger.script.push_back({TriggerSource::Result::kTimeout, Timestamp{}});
  edges(700, 701);
  ASSERT_TRUE(cycle.step(clock));
  ASSERT_TRUE(cycle.step(clock));
  ASSERT_TRUE(cycle.step(clock));  // the timeout
  EXPECT_TRUE(health.fault.load());
  EXPECT_EQ(count(counters.trigger_timeouts), 1u);
  ASSERT_TRUE(cycle.step(clock));
  EXPECT_FALSE(health.fault.load());
  ASSERT_TRUE(cycle.step(clock));
  EXPECT_EQ(count(counters.trigger_gaps), 0u);  // the loss was counted as a timeout, not as 697 missed edges
  EXPECT_EQ(count(counters.missed_edges), 0u);
}

TEST_F(AcquisitionCycleTest, ATriggerErrorBacksOffBeforeWaitingAgain) {
  clock.set(Timestamp::from_ns(1000000000));
  trigger.script.push_back({TriggerSource::Result::kError, Timestamp{}});
  ASSERT_TRUE(cycle.step(clock));
  EXPECT_EQ(count(counters.trigger_errors), 1u);
  EXPECT_TRUE(health.fault.load());
  EXPECT_EQ(clock.peek(), Timestamp::from_ns(1000000000) + AcquisitionCycle::kErrorBackoff);
}

TEST_F(AcquisitionCycleTest, ReadFailuresAndAFullRingAreCounted) {
  edges(1, 2);
  gyro.fail = true;
  ASSERT_TRUE(cycle.step(clock));
  EXPECT_EQ(count(counters.gyro_read_failures), 1u);
  gyro.fail = false;
  GyroEntry filler{};
  while (ring->try_push(filler)) {
  }
  ASSERT_TRUE(cycle.step(clock));
  EXPECT_EQ(count(counters.gyro_ring_drops), 1u);
  EXPECT_EQ(count(counters.gyro_edges), 2u);
}

TEST_F(AcquisitionCycleTest, RunMarksTheThreadRunningAndStopsOnStop) {
  edges(1, 3);
  cycle.run(clock);
  EXPECT_FALSE(health.running.load());
  EXPECT_EQ(count(counters.gyro_edges), 3u);
  EXPECT_EQ(health.heartbeat_ns.load(), (edge(3) + trigger.wake_latency).ns());
}

}  // namespace
}  // namespace orientd
