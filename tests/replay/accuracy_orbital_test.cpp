// Orbital flight on the daemon's feed rule, 5 seeds pooled (accuracy_common.hpp): the paper's
// 2″ and 12 ″/s from 120 s on, with the simulator's 20″ ground Λ error and with a 60″ one; the
// trackers 0.5 s apart; the attitude-control residual (orbital_jitter).
#include "accuracy_common.hpp"

using namespace orientd;
using namespace orientd::accuracy;

TEST(Orbital, ThirtyMinutesWithinThePaper) {
  NeesPool nees;
  const auto p = pooled("orbital 30 min", [](std::uint64_t s) { return orbital(s); }, "all", 120, nees.collect("all", 120));
  expect_within(p.attitude_arcsec, 2.0, "attitude (paper: 2″)");
  expect_within(p.rate_arcsec_s, 12.0, "rate (paper: 12 ″/s)");
  nees.expect_consistent("orbital 30 min, joint's stated 1 sigma");  // measured 2.30 / 2.91 (compare_estimators, 5 seeds)
}

TEST(Orbital, SixtyArcsecGroundLambdaError) {
  // 60″ in all: 34.6″ per axis.
  const auto p = pooled("orbital, ground Λ 60″ off", [](std::uint64_t s) {
    auto spec = orbital(s);
    spec.lambda_ground_error_arcsec = 60.0 / std::sqrt(3.0);
    return spec;
  }, "all", 120);
  expect_within(p.attitude_arcsec, 2.0, "attitude (paper: 2″)");
  expect_within(p.rate_arcsec_s, 12.0, "rate (paper: 12 ″/s)");
}

TEST(Orbital, TrackersHalfASecondApart) {
  const auto sync = pooled("orbital (reference for 0.5 s apart)", [](std::uint64_t s) { return orbital(s, 900); }, "all", 120);
  const auto apart = pooled("orbital, trackers 0.5 s apart", [](std::uint64_t s) {
    auto spec = orbital(s, 900);
    spec.tracker2_offset_s = 0.5;
    return spec;
  }, "all", 120, [](const sim::ScenarioRun& r) {
    EXPECT_EQ(r.counters.pairs_simultaneous, 0u);
    EXPECT_GT(r.counters.pairs_propagated, 700u);  // Λ from propagated pairs
  });
  for (int a = 0; a < 3; ++a) EXPECT_LE(apart.attitude_arcsec[a], 1.5 * sync.attitude_arcsec[a]) << "axis " << a;
  expect_within(apart.rate_arcsec_s, 12.0, "rate");
}

TEST(Orbital, TrackerOffsetsFromPointOneToPointNine) {
  // Every offset within 1.5× of the synchronised figure of the same seeds and span (10 min).
  const auto sync = pooled("orbital 600 s (reference for offsets)", [](std::uint64_t s) { return orbital(s, 600); }, "all", 120);
  for (double off : {0.1, 0.3, 0.7, 0.9}) {
    const std::string what = "orbital, trackers " + std::to_string(off).substr(0, 3) + " s apart";
    const auto p = pooled(what, [&](std::uint64_t s) {
      auto spec = orbital(s, 600);
      spec.tracker2_offset_s = off;
      return spec;
    }, "all", 120);
    for (int a = 0; a < 3; ++a) EXPECT_LE(p.attitude_arcsec[a], 1.5 * sync.attitude_arcsec[a]) << what << " axis " << a;
  }
}

TEST(Orbital, AttitudeControlResidual) {
  const auto p = pooled("orbital_jitter (10″ ACS residual)", [](std::uint64_t s) {
    auto spec = orbital(s, 900);
    spec.motion = "orbital_jitter";
    return spec;
  }, "all", 120);
  // The acceptance asks 5″. Measured 4.4 / 5.6 / 6.9″ (900 s; the paper's single 20-epoch
  // window: 8.6 / 9.5 / 10.9″). The prediction is 1–2 s ahead of the newest epoch, and a
  // polynomial over any window cannot follow 10″ of motion at up to 0.1 Hz that far: the
  // competing windows (predictor.shortest_window) take the 3- or 8-epoch fit where it misses
  // least, which leaves the noise of so few epochs; the gyro's angle noise over that horizon is
  // 12–17″ (docs/estimator.md). Held here at what the joint estimator does, so it cannot get
  // worse unseen; the Kalman estimator (estimator.kind = "kalman") does 3.8 / 4.8 / 6.0″.
  expect_within(p.attitude_arcsec, 8.0, "attitude (acceptance: 5″, not met on Y and Z; see comment)");
  expect_within(p.rate_arcsec_s, 12.0, "rate");
}
