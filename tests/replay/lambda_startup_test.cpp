// Λ from the first pair on: from a 60″ ground error, each axis of Λ after N = 30, 100 and 300
// simultaneous pairs within 1.5× of what N pairs allow (one pair measures Λ to σ1 per axis:
// ≈ 2.8″ about the axis both trackers see well, ≈ 20″ about the two others, so σ1/√N), pooled
// over 5 seeds; and the attitude within 3″ per axis from 120 s, within 2″ from 300 s.
//
// Measured twice: with white tracker noise only (the acceptance as stated), and with the
// simulator's slowly varying tracker error on top, whose floor the second test's bounds add.
#include "accuracy_common.hpp"

#include "pipeline/replay.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

struct Startup {
  std::array<Vec3, 3> lambda_rms{};  // at the checkpoints, pooled
  Vec3 sigma1 = Vec3::Zero();        // one pair's 1σ per st1 axis, ″
  Vec3 att_120 = Vec3::Zero(), att_300 = Vec3::Zero();
};

const std::array<int, 3> checkpoints = {30, 100, 300};

Startup measure(double lf_sigma_arcsec, const char* kind = "joint") {
  Startup out;
  std::array<Vec3, 3> sq{};
  for (auto& v : sq) v = Vec3::Zero();
  Vec3 sigma1 = Vec3::Zero();
  Vec3 att_120 = Vec3::Zero(), att_300 = Vec3::Zero();
  for (const auto seed : kSeeds) {
    auto spec = orbital(seed, 600);
    spec.lambda_ground_error_arcsec = 60.0 / std::sqrt(3.0);
    spec.tracker_lf_sigma_arcsec = lf_sigma_arcsec;
    const auto d = sim::generate(spec);
    // One pair's 1σ per st1 axis from the configured tracker accuracies (as the estimator does).
    const Mat3 st1_from_st2 = d.true_lambda.toRotationMatrix().transpose();
    const Vec3 s = d.config.tracker.sigma_rad;
    sigma1 = (s.cwiseAbs2() + st1_from_st2.cwiseAbs2() * s.cwiseAbs2()).cwiseSqrt() * kArcsecPerRad;
    auto config = d.config;
    config.kind = kind;
    auto est = make_estimator(config);
    std::size_t next = 0;
    std::vector<EstimatorOutput> outputs;
    replay(*est, d.gyro, d.trackers, d.feed, [&](const EstimatorOutput& o) {
      outputs.push_back(o);
      const auto pairs = est->counters().pairs_simultaneous;
      if (next < checkpoints.size() && pairs >= static_cast<std::uint64_t>(checkpoints[next])) {
        const Vec3 e = log_rotvec(d.true_lambda.conjugate() * est->lambda()) * kArcsecPerRad;
        std::printf("seed %llu  N=%3d  Λ error %6.2f %6.2f %6.2f ″\n", static_cast<unsigned long long>(seed), checkpoints[next],
                    e[0], e[1], e[2]);
        sq[next] += e.cwiseAbs2();
        ++next;
      }
    });
    EXPECT_EQ(next, checkpoints.size());
    const std::vector<sim::Phase> phases = {{"120-300", Timestamp{} + Duration::from_s(120), Timestamp{} + Duration::from_s(300)},
                                            {"300-", Timestamp{} + Duration::from_s(300), Timestamp{} + Duration::from_s(700)}};
    const auto ev = sim::evaluate(d.truth, outputs, phases, Timestamp{} + Duration::from_s(120));
    for (int a = 0; a < 3; ++a) {
      att_120[a] += std::pow(sim::find_phase(ev, "120-300").attitude_arcsec.rms[a], 2);
      att_300[a] += std::pow(sim::find_phase(ev, "300-").attitude_arcsec.rms[a], 2);
    }
  }
  const double n_seeds = static_cast<double>(kSeeds.size());
  for (std::size_t k = 0; k < checkpoints.size(); ++k) out.lambda_rms[k] = (sq[k] / n_seeds).cwiseSqrt();
  out.sigma1 = sigma1;
  out.att_120 = (att_120 / n_seeds).cwiseSqrt();
  out.att_300 = (att_300 / n_seeds).cwiseSqrt();
  for (std::size_t k = 0; k < checkpoints.size(); ++k) {
    const Vec3& rms = out.lambda_rms[k];
    const Vec3 allowed = sigma1 / std::sqrt(static_cast<double>(checkpoints[k]));
    std::printf("%s  N=%3d  Λ error pooled %6.2f %6.2f %6.2f ″   σ1/√N %6.2f %6.2f %6.2f ″  (slow tracker error %.1f″)\n",
                kind, checkpoints[k], rms[0], rms[1], rms[2], allowed[0], allowed[1], allowed[2], lf_sigma_arcsec);
  }
  std::printf("%s  attitude 120–300 s %6.2f %6.2f %6.2f ″   from 300 s %6.2f %6.2f %6.2f ″ (60″ ground Λ error, slow tracker error %.1f″)\n",
              kind, out.att_120[0], out.att_120[1], out.att_120[2], out.att_300[0], out.att_300[1], out.att_300[2], lf_sigma_arcsec);
  return out;
}

void expect_lambda_within(const Startup& s, double floor_arcsec) {
  for (std::size_t k = 0; k < checkpoints.size(); ++k)
    for (int a = 0; a < 3; ++a)
      EXPECT_LE(s.lambda_rms[k][a], 1.5 * std::hypot(s.sigma1[a] / std::sqrt(static_cast<double>(checkpoints[k])), floor_arcsec))
          << "N=" << checkpoints[k] << " axis " << a;
}

// White tracker noise only: what N pairs allow, as the acceptance states it.
void expect_follows_the_data(const char* kind) {
  const auto s = measure(0.0, kind);
  expect_lambda_within(s, 0.0);
  expect_within(s.att_120, 3.0, std::string(kind) + ", attitude from 120 s");
  expect_within(s.att_300, 2.0, std::string(kind) + ", attitude from 300 s");
}

// The simulator's default: 1″ per axis and tracker, periods of 1–10 min, which pairs within a
// few minutes do not average. Λ then converges to σ1/√N ⊕ √2·1″ (both trackers' slow errors).
// The attitude about tracker 1's boresight comes from tracker 2 through Λ: it carries Λ's error
// and tracker 2's own slow error, √3·1″ together; its bounds are the acceptance's (3″ from
// 120 s, 2″ from 300 s) with that floor in quadrature, not the acceptance's own, which hold
// only without the slow error.
void expect_follows_the_data_with_the_slow_error(const char* kind) {
  const double lf = sim::ScenarioSpec{}.tracker_lf_sigma_arcsec;
  const auto s = measure(lf, kind);
  expect_lambda_within(s, std::sqrt(2.0) * lf);
  expect_within(s.att_120, std::hypot(3.0, std::sqrt(3.0) * lf), std::string(kind) + ", attitude from 120 s");
  expect_within(s.att_300, std::hypot(2.0, std::sqrt(3.0) * lf), std::string(kind) + ", attitude from 300 s");
}

}  // namespace

TEST(LambdaStartup, FollowsTheDataFromTheFirstPair) { expect_follows_the_data("joint"); }

// Measured 3.43″ and 2.01″ on Z (1.17 / 1.65 / 3.43″ from 120 s, 1.13 / 1.81 / 2.01″ from 300 s).
TEST(LambdaStartup, WithTheSlowTrackerError) { expect_follows_the_data_with_the_slow_error("joint"); }

// The kalman kind shares the Λ estimator (its pairs come from the horizon's filter, and from a
// filter carried to the partner's exposure when the trackers are not synchronised); its attitude
// about tracker 1's boresight carries Λ's error the same way. The same bounds, both ways.
// Measured: white noise only 0.99 / 1.31 / 2.46″ from 120 s and 0.85 / 1.11 / 1.59″ from 300 s;
// with the slow error 1.30 / 1.66 / 3.43″ and 1.07 / 1.74 / 1.95″ (the joint kind 3.43″ and
// 2.01″ on Z). Z from 120 s is mostly seed 1's draw: its Λ is 5.9″ off about Z after 100 pairs
// (3.8″ without the slow error, against σ1/√100 = 2.0″), in both kinds.
TEST(LambdaStartup, KalmanKindFollowsTheDataFromTheFirstPair) {
  expect_follows_the_data("kalman");
  expect_follows_the_data_with_the_slow_error("kalman");
}

namespace {

// The start with the rate sensors uncalibrated (below), a fraction `missing` of their samples
// lost; the bounds of the test below.
void expect_start_holds_prediction(double missing, const char* what) {
  Vec3 sq = Vec3::Zero();
  std::uint64_t cuts = 0;
  for (const auto seed : kSeeds) {
    auto spec = orbital(seed, 120);
    spec.offset_error_arcsec_s = 60.0;
    spec.lambda_ground_error_arcsec = 60.0 / std::sqrt(3.0);
    spec.gyro_missing_probability = missing;
    const auto r = sim::run_scenario(spec, 30.0);
    const auto& att = sim::find_phase(r.eval, "all").attitude_arcsec;
    std::printf("seed %llu  30–120 s, %s: att RMS %6.2f %6.2f %6.2f ″ max %6.2f %6.2f %6.2f ″  condition-(6) cuts %llu, "
                "cond4 cuts %llu, outliers %llu (forced %llu), gaps %llu, gyro outputs %llu\n",
                static_cast<unsigned long long>(seed), what, att.rms[0], att.rms[1], att.rms[2], att.max[0], att.max[1], att.max[2],
                static_cast<unsigned long long>(r.counters.cond6_fail), static_cast<unsigned long long>(r.counters.cond4_fail),
                static_cast<unsigned long long>(r.counters.tracker_outlier + r.counters.tracker_outlier_cond4),
                static_cast<unsigned long long>(r.counters.tracker_outlier_forced),
                static_cast<unsigned long long>(r.counters.gyro_gaps), static_cast<unsigned long long>(r.counters.outputs_gyro));
    cuts += r.counters.cond6_fail;
    for (int a = 0; a < 3; ++a) {
      sq[a] += att.rms[a] * att.rms[a];
      EXPECT_LE(att.max[a], 25.0) << "seed " << seed << " axis " << a;
    }
  }
  const Vec3 pooled = (sq / static_cast<double>(kSeeds.size())).cwiseSqrt();
  std::printf("30–120 s, %s, POOLED att RMS %6.2f %6.2f %6.2f ″; %llu condition-(6) cuts\n", what, pooled[0], pooled[1],
              pooled[2], static_cast<unsigned long long>(cuts));
  EXPECT_EQ(cuts, 0u);
  expect_within(pooled, 5.0, what);
}

}  // namespace

// The rate sensors before their in-flight calibration: the ground offsets off by twice the
// simulator's default (60 ″/s per axis, 1σ), Λ 60″ off. A good prediction must not be replaced
// by the uncalibrated gyro path: condition (6) compares the two, and a 1–1.5 s old anchor with a
// 60 ″/s offset puts the path ≈ 90″ away, past ζ = 76″. Before the path's demonstrated error
// widened (6)'s threshold and the outlier limit (JointEstimator::track_gyro_error), the five
// seeds had 31 such cuts, all in their first 30 s (each up to a second of gyro output 60–450″
// off), 28 epochs rejected as "outliers" against the biased path (two in a row, until a third
// forced itself in) and 685 gyro outputs; with it, 0 cuts, 2 outliers and 228 gyro outputs
// (the first seconds before M0 epochs, and the condition-(4) cuts). Held: no condition-(6) cut at all, and from 30 s (the offsets'
// in-flight estimates settle within about 30 s, docs/estimator.md) to 120 s no output worse
// than 25″ on any axis and the pooled RMS within 5″ per axis (Λ is still converging: about 30
// pairs by 30 s measure it to 20″/√30 ≈ 3.7″ about tracker 1's boresight, Z).
TEST(StartUp, UncalibratedRateSensorsDoNotOverrideAGoodPrediction) {
  expect_start_holds_prediction(sim::ScenarioSpec{}.gyro_missing_probability, "offsets 60″/s off");
}

// The same start with rate-sensor samples lost often (1 % of them, about 7 gaps a second; the
// emulated PREEMPT_RT arm64 board lost about 4 a second under load), the same bounds. Few paths
// a second long between epochs are then clean. Measured 2026-12-22 before the fix, seeds 1 and
// 5 rejected 74 epochs each as outliers and seed 1 gave 128 gyro outputs up to 450″ off: every
// calibration interval missed more than 1 % of its time, so the offsets stayed 150″/s off all
// run, and the path's error, measured only on clean paths, never widened the outlier limit. Now
// the mean signal interpolates lost samples and bridged paths measure the path's error.
TEST(StartUp, FrequentRateSensorGapsDoNotOverrideAGoodPrediction) {
  expect_start_holds_prediction(0.01, "offsets 60″/s off, 1 % of samples lost");
}
