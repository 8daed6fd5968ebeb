// Hostile input to the estimator: every rejection counted, no output ever non-finite.
#include <gtest/gtest.h>

#include "pipeline/estimator.hpp"
#include "pipeline/replay.hpp"
#include "sim/scenario.hpp"

using namespace orientd;

namespace {
bool finite(const EstimatorOutput& o) {
  return o.q_inertial_from_body.coeffs().allFinite() && o.omega_body_rad_s.allFinite() &&
         std::fabs(o.q_inertial_from_body.norm() - 1.0) < 1e-9;
}
}  // namespace

TEST(EstimatorInput, GarbageIsCountedAndNeverPoisonsOutput) {
  sim::ScenarioSpec spec;
  spec.base_config.kind = "joint";
  spec.duration_s = 120;
  auto d = sim::generate(spec);
  // Corrupt: NaN and non-unit quaternions, duplicates, out of order, stale, bad id, future exposure.
  std::vector<TrackerSample> tr;
  for (std::size_t i = 0; i < d.trackers.size(); ++i) {
    tr.push_back(d.trackers[i]);
    if (i % 17 == 5) {
      TrackerSample b = d.trackers[i];
      b.t_exposure = b.t_exposure + Duration::from_ms(300);
      b.q_inertial_from_st = Quat(std::nan(""), 0, 0, 0);
      tr.push_back(b);
    }
    if (i % 19 == 7) {
      TrackerSample b = d.trackers[i];
      b.t_exposure = b.t_exposure + Duration::from_ms(400);
      b.q_inertial_from_st.coeffs() *= 1.1;
      tr.push_back(b);
    }
    if (i % 23 == 3) tr.push_back(d.trackers[i]);  // duplicate
    if (i % 29 == 9 && i > 4) {
      TrackerSample b = d.trackers[i - 4];          // out of order (older exposure)
      b.t_arrival = d.trackers[i].t_arrival;
      tr.push_back(b);
    }
    if (i % 31 == 1) {
      TrackerSample b = d.trackers[i];
      b.t_exposure = b.t_arrival - Duration::from_s(10);  // stale
      tr.push_back(b);
    }
    if (i % 37 == 2) {
      TrackerSample b = d.trackers[i];
      b.tracker = 7;
      tr.push_back(b);
    }
    if (i % 41 == 2) {
      TrackerSample b = d.trackers[i];
      b.t_exposure = b.t_arrival + Duration::from_s(1);  // exposure in the future
      tr.push_back(b);
    }
  }
  std::vector<GyroSample> g;
  for (std::size_t i = 0; i < d.gyro.size(); ++i) {
    g.push_back(d.gyro[i]);
    if (i % 997 == 3) g.push_back(d.gyro[i]);  // duplicate time
    if (i % 1009 == 4) {
      GyroSample b = d.gyro[i];
      b.t = b.t + Duration::from_ns(1);
      b.u[1] = std::nan("");
      g.push_back(b);
    }
  }
  auto est = make_estimator(d.config);
  std::size_t n = 0, bad = 0;
  replay(*est, g, tr, d.feed, [&](const EstimatorOutput& o) {
    ++n;
    bad += !finite(o);
  });
  const auto& c = est->counters();
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(n, 1000u);
  EXPECT_GT(c.tracker_rejected_quat, 0u);
  EXPECT_GT(c.tracker_duplicate, 0u);
  EXPECT_GT(c.tracker_out_of_order, 0u);
  EXPECT_GT(c.tracker_rejected_stale, 0u);
  EXPECT_GT(c.tracker_rejected_id, 0u);
  EXPECT_GT(c.tracker_rejected_time, 0u);
  EXPECT_GT(c.gyro_rejected_time, 0u);
  EXPECT_GT(c.gyro_rejected_value, 0u);
  EXPECT_GT(c.outputs_predict, n / 2);  // still working
}

TEST(EstimatorInput, OutlierThePairCannotSeeIsCaughtByTheGyroVote) {
  // Tracker 2 is tracker 1 turned 90° about X, so tracker 1's Y is tracker 2's boresight: a 40″
  // error of tracker 1 about Y passes the pair gate (20″ boresight noise) and lands in the fused
  // attitude. Condition (4) fails, the gyro sides with the fit, and the epoch is rejected.
  sim::ScenarioSpec spec;
  spec.base_config.kind = "joint";
  spec.duration_s = 200;
  spec.seed = 3;
  auto d = sim::generate(spec);
  std::size_t hit = 0;
  for (auto& t : d.trackers)
    if (t.tracker == 1 && t.t_exposure == Timestamp::from_ns(150'000'000'000)) {
      t.q_inertial_from_st = (t.q_inertial_from_st * exp_rotvec(Vec3(0, 40, 0) * kRadPerArcsec)).normalized();
      ++hit;
    }
  ASSERT_EQ(hit, 1u);
  // The same run without the injected error, for the count of epochs it already holds odd.
  std::uint64_t baseline_cond4 = 0;
  {
    auto clean = sim::generate(spec);
    auto e0 = make_estimator(clean.config);
    replay(*e0, clean.gyro, clean.trackers, clean.feed, [](const EstimatorOutput&) {});
    baseline_cond4 = e0->counters().tracker_outlier_cond4;
  }
  auto est = make_estimator(d.config);
  double worst_arcsec = 0;
  std::size_t j = 0;
  replay(*est, d.gyro, d.trackers, d.feed, [&](const EstimatorOutput& o) {
    while (j < d.truth.size() && d.truth[j].t < o.t) ++j;
    if (o.t > Timestamp::from_ns(145'000'000'000) && o.t < Timestamp::from_ns(160'000'000'000))
      worst_arcsec = std::max(worst_arcsec, angle_between(o.q_inertial_from_body, d.truth[j].q_inertial_from_body) * kArcsecPerRad);
  });
  EXPECT_EQ(est->counters().tracker_outlier_cond4, baseline_cond4 + 1);
  EXPECT_EQ(est->counters().pairs_rejected, 0u);  // the pair gate could not see it
  EXPECT_LT(worst_arcsec, 10.0);
}

TEST(EstimatorInput, SamplesThatStopHoldTheRateAndFlagTheOutput) {
  // A lost trigger: the rate sensors' samples stop at 100 s while outputs are still asked for.
  // The rate must stay near its last value (no extrapolated line fit) and the output must say
  // its gyro is degraded; before the stop it must not.
  sim::ScenarioSpec spec;
  spec.base_config.kind = "joint";
  spec.duration_s = 104;
  spec.motion = "orbital";
  auto d = sim::generate(spec);
  const Timestamp stop = Timestamp::from_ns(100'000'000'000);
  std::vector<GyroSample> g;
  std::vector<TrackerSample> tr;
  for (const auto& s : d.gyro)
    if (s.t < stop) g.push_back(s);
  for (const auto& s : d.trackers)
    if (s.t_arrival < stop) tr.push_back(s);
  auto est = make_estimator(d.config);
  std::size_t flagged_before = 0;
  replay(*est, g, tr, d.feed, [&](const EstimatorOutput& o) {
    if (o.t > Timestamp::from_ns(90'000'000'000)) flagged_before += (o.flags & kFlagGyroDegraded) != 0;
  });
  EXPECT_EQ(flagged_before, 0u);
  const Vec3 truth_rate = d.truth.back().omega_body_rad_s;  // orbital: a constant rate
  double worst_rate_after = 0;
  for (int k = 2; k <= 30; ++k) {  // 0.2 .. 3 s after the last sample
    const EstimatorOutput o = est->output_at(stop + Duration::from_ms(100) * k);
    EXPECT_NE(o.flags & kFlagGyroDegraded, 0u) << k;
    EXPECT_TRUE(finite(o)) << k;
    worst_rate_after = std::max(worst_rate_after, (o.omega_body_rad_s - truth_rate).norm() * kArcsecPerRad);
  }
  EXPECT_LT(worst_rate_after, 60.0);  // the held rate: the filter's noise, not an extrapolation
}
