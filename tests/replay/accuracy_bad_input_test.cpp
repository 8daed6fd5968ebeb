// Recovery from bad input on the daemon's feed rule: outliers flagged valid, both trackers out
// for 30 s, an offset step, one tracker dead, or out for a minute and back. Each is held to 2× the nominal figure of the same
// seeds (5 seeds pooled), except where the physics sets another bound (said at the bound).
#include "accuracy_common.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nominal_ = new Pooled(pooled("orbital 600 s (nominal)", [](std::uint64_t s) { return orbital(s, 600); }, "all", 120));
  }
  static void TearDownTestSuite() { delete nominal_; }
  static void expect_recovered(const Pooled& p, const char* what) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(p.attitude_arcsec[a], 2.0 * nominal_->attitude_arcsec[a]) << what << " axis " << a;
      EXPECT_LE(p.rate_arcsec_s[a], 2.0 * nominal_->rate_arcsec_s[a]) << what << " axis " << a;
    }
  }
  static Pooled* nominal_;
};
Pooled* BadInput::nominal_ = nullptr;

}  // namespace

TEST_F(BadInput, OutliersFlaggedValid) {
  const auto p = pooled("outliers 3% flagged valid", [](std::uint64_t s) {
    auto spec = orbital(s, 600);
    spec.outlier_probability = 0.03;
    return spec;
  }, "all", 120, [](const sim::ScenarioRun& r) {
    EXPECT_GT(r.counters.tracker_outlier + r.counters.tracker_outlier_cond4 + r.counters.pairs_rejected, 10u);
  });
  expect_recovered(p, "outliers");
}

TEST_F(BadInput, BothTrackersOut30Seconds) {
  const auto p = pooled("30 s after a 30 s dropout", [](std::uint64_t s) {
    auto spec = orbital(s, 600);
    spec.dropout_start_s = 200;
    spec.dropout_length_s = 30;
    return spec;
  }, "recover", 120, [](const sim::ScenarioRun& r) {
    EXPECT_GE(r.counters.tracker_flagged_invalid, 58u);
    EXPECT_GT(r.counters.window_restarts, 0u);
  });
  expect_recovered(p, "dropout");
}

TEST_F(BadInput, GyroOffsetStep) {
  const auto p = pooled("30 s after a 100″/s offset step", [](std::uint64_t s) {
    auto spec = orbital(s, 600);
    spec.gyro_steps.push_back({200.0, 1, 100.0 * kRadPerArcsec});
    return spec;
  }, "gyrostep", 120, [](const sim::ScenarioRun& r) { EXPECT_GT(r.counters.offset_steps_detected, 0u); });
  expect_recovered(p, "offset step");
}

// Tracker 2 silent for a minute, then back: the minute's single-tracker epochs are in the
// window when the pairs return, and the pairs must take over at once (the outputs "predict"
// again), not be cut as departures from a fit that knows tracker 1's boresight only to 20″.
TEST_F(BadInput, TrackerTwoBackAfterAMinute) {
  const auto p = pooled("30 s after tracker 2 is back from 60 s out", [](std::uint64_t s) {
    auto spec = orbital(s, 400);
    spec.tracker2_dead_after_s = 200;
    spec.tracker2_back_after_s = 260;
    return spec;
  }, "back2", 120, [](const sim::ScenarioRun& r) {
    EXPECT_GT(r.counters.epochs_single1, 50u);
    const auto& d = sim::find_phase(r.eval, "dead2");
    EXPECT_GT(d.source_counts[3], d.count * 9 / 10);  // reported as "single" while out
    const auto& back = sim::find_phase(r.eval, "back2");
    // The first result of tracker 2 arrives 1 s after its exposure: ≤ 1.5 s of "single" before.
    EXPECT_GE(back.source_counts[1], back.count - 15);
  });
  expect_recovered(p, "tracker 2 back");
}

TEST_F(BadInput, OneTrackerDead) {
  const auto p = pooled("tracker 2 dead (from 30 s after)", [](std::uint64_t s) {
    auto spec = orbital(s, 600);
    spec.tracker2_dead_after_s = 200;
    return spec;
  }, "dead2", 120, [](const sim::ScenarioRun& r) {
    EXPECT_GT(r.counters.epochs_single1, 300u);
    const auto& d = sim::find_phase(r.eval, "dead2");
    EXPECT_GT(d.source_counts[3], d.count / 2);  // reported as "single"
  });
  // X and Y keep the fused accuracy (within 2×); about tracker 1's boresight a single tracker
  // has 20″ noise instead of 2″, so Z is held to the single-tracker bound (SPEC A.5).
  for (int a = 0; a < 2; ++a) EXPECT_LE(p.attitude_arcsec[a], 2.0 * nominal_->attitude_arcsec[a]) << a;
  EXPECT_LE(p.attitude_arcsec[2], 20.0);
  for (int a = 0; a < 3; ++a) EXPECT_LE(p.rate_arcsec_s[a], 2.0 * nominal_->rate_arcsec_s[a]) << a;
}
