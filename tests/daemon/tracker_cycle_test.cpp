// The tracker thread's cycle on a virtual clock with a scripted source: every result that is
// there is taken and pushed, the link state follows each tracker, a full ring is counted, and
// the wait is bounded by the next due result and by the 10 Hz heartbeat.
#include "daemon/runtime/tracker_cycle.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <limits>
#include <memory>

#include "tests/daemon/virtual_clock.hpp"

namespace orientd {
namespace {

using test::VirtualClock;

class ScriptedTrackers final : public TrackerSource {
 public:
  Timestamp next_due() const override {
    return rows.empty() ? Timestamp::from_ns(std::numeric_limits<std::int64_t>::max() / 2) : rows.front().t_arrival;
  }
  bool take(Timestamp now, TrackerSample& out) override {
    if (rows.empty() || rows.front().t_arrival > now) return false;
    out = rows.front();
    rows.pop_front();
    return true;
  }
  void add(int tracker, Timestamp arrival, bool valid = true) {
    TrackerSample s;
    s.tracker = tracker;
    s.t_arrival = arrival;
    s.t_exposure = arrival - Duration::from_ms(900);
    s.valid = valid;
    rows.push_back(s);
  }
  std::deque<TrackerSample> rows;
};

Timestamp ms(std::int64_t v) { return Timestamp::from_ns(v * 1000000); }

class TrackerCycleTest : public ::testing::Test {
 protected:
  std::uint64_t count(const std::atomic<std::uint64_t>& a) const { return a.load(); }

  VirtualClock clock{ms(0)};
  ScriptedTrackers source;
  std::unique_ptr<TrackerRing> ring = std::make_unique<TrackerRing>();
  TrackerLinkState links;
  RuntimeCounters counters;
  ThreadHealth health;
  TrackerCycle cycle{TrackerCycleLinks{source, *ring, links, counters, health}};
};

TEST_F(TrackerCycleTest, TakesEveryResultDueAndLeavesTheRest) {
  source.add(1, ms(1000));
  source.add(2, ms(1010), false);
  source.add(1, ms(2000));
  clock.set(ms(1020));
  cycle.step(clock);
  EXPECT_EQ(count(counters.tracker_samples), 2u);
  EXPECT_EQ(ring->size_approx(), 2u);
  EXPECT_EQ(source.rows.size(), 1u);
  EXPECT_EQ(links.last_arrival_ns[0].load(), ms(1000).ns());
  EXPECT_EQ(links.last_arrival_ns[1].load(), ms(1010).ns());
  EXPECT_TRUE(links.last_valid[0].load());
  EXPECT_FALSE(links.last_valid[1].load());  // the tracker's own flag, passed on
  TrackerEntry e;
  ASSERT_TRUE(ring->try_pop(e));
  EXPECT_EQ(e.sample.tracker, 1);
  EXPECT_EQ(e.sample.t_arrival_ns, ms(1000).ns());
  EXPECT_EQ(health.heartbeat_ns.load(), ms(1020).ns());
}

TEST_F(TrackerCycleTest, TheWaitEndsAtTheNextDueResultOrAfter100ms) {
  source.add(1, ms(1030));
  EXPECT_EQ(cycle.wait_limit(ms(1000)), Duration::from_ms(30));
  EXPECT_EQ(cycle.wait_limit(ms(1040)), Duration{});  // overdue: look at once
  source.rows.clear();
  EXPECT_EQ(cycle.wait_limit(ms(1000)), TrackerCycle::kMaxWait);  // nothing due: the heartbeat still runs at 10 Hz
}

TEST_F(TrackerCycleTest, AFullRingDropsTheNewestAndCounts) {
  TrackerEntry filler{};
  while (ring->try_push(filler)) {
  }
  source.add(1, ms(10));
  clock.set(ms(20));
  cycle.step(clock);
  EXPECT_EQ(count(counters.tracker_ring_drops), 1u);
  EXPECT_EQ(count(counters.tracker_samples), 1u);
}

}  // namespace
}  // namespace orientd
