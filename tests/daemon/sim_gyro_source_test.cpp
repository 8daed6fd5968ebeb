// The built-in simulated rate sensors behind a real trigger (io.trigger = "gpio"): one simulated
// sample per edge, stamped with the edge's time, counted on the trigger's clock, so the edges the
// daemon misses lose their samples instead of delaying every later one.
#include "daemon/sources/sim_sources.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace orientd;

namespace {

constexpr double kHz = 350.0;

// Samples k = 0..n−1 at t0 + round(k·1e9/kHz) ns, the value u[0] = k to tell them apart; the
// simulator's own lost ones left out.
SimWorld world(int n, Timestamp t0, const std::vector<int>& lost = {}) {
  SimWorld w;
  w.t0 = t0;
  for (int k = 0; k < n; ++k) {
    if (std::find(lost.begin(), lost.end(), k) != lost.end()) continue;
    GyroSample g{t0 + Duration::from_ns(std::llround(k * 1e9 / kHz)), {}};
    g.u[0] = k;
    w.data.gyro.push_back(g);
  }
  return w;
}

Timestamp edge(Timestamp t0, double periods, double jitter_ns = 0.0) {
  return t0 + Duration::from_ns(std::llround(periods * 1e9 / kHz + jitter_ns));
}

}  // namespace

TEST(SimGyroSource, EdgesTakeTheirOwnSamplesAndMissedEdgesLoseTheirs) {
  const Timestamp t0 = Timestamp::from_ns(5'000'000'000);
  const Timestamp e0 = Timestamp::from_ns(77'123'456'789);  // the trigger's clock: any origin
  const SimWorld w = world(100, t0);
  SimGyroSource src(w, /*follow_edges=*/true, kHz);
  GyroSample s;
  // Edges 0, 1, 2 with emulated jitter (±0.4 period), then 3 to 6 missed, then 7, 8.
  const double jitter_ns[] = {0.0, 1.1e6, -1.0e6};
  for (int k = 0; k < 3; ++k) {
    const Timestamp e = edge(e0, k, jitter_ns[k]);
    ASSERT_TRUE(src.read(e, s));
    EXPECT_EQ(s.u[0], k);
    EXPECT_EQ(s.t, e);  // stamped with its edge
  }
  ASSERT_TRUE(src.read(edge(e0, 7, 0.3e6), s));
  EXPECT_EQ(s.u[0], 7);  // the four missed edges' samples are lost, the stream is not delayed
  ASSERT_TRUE(src.read(edge(e0, 8), s));
  EXPECT_EQ(s.u[0], 8);
}

TEST(SimGyroSource, TheTimerTriggerTakesTheSampleAtItsInstant) {
  const Timestamp t0 = Timestamp::from_ns(1'000'000'000);
  const SimWorld w = world(50, t0, {10});
  SimGyroSource src(w, /*follow_edges=*/false, kHz);
  GyroSample s;
  ASSERT_TRUE(src.read(edge(t0, 3), s));  // a late wake-up skipped 0–2
  EXPECT_EQ(s.u[0], 3);
  EXPECT_EQ(s.t, edge(t0, 3));
  EXPECT_FALSE(src.read(edge(t0, 10), s));  // lost by the simulator: a read failure
  ASSERT_TRUE(src.read(edge(t0, 11), s));
  EXPECT_EQ(s.u[0], 11);
}

TEST(SimGyroSource, TheEndOfTheSimulatedRunIsAReadFailure) {
  const Timestamp t0 = Timestamp::from_ns(0);
  const SimWorld w = world(3, t0);
  SimGyroSource src(w, true, kHz);
  GyroSample s;
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(src.read(edge(t0, k), s));
  EXPECT_FALSE(src.read(edge(t0, 3), s));
}
