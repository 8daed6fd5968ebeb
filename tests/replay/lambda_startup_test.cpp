// Λ from the first pair on: from a 60″ ground error, each axis of Λ after N = 30, 100 and 300
// simultaneous pairs within 1.5× of what N pairs allow (one pair measures Λ to σ1 per axis:
// ≈ 2.8″ about the axis both trackers see well, ≈ 20″ about the two others, so σ1/√N), pooled
// over 5 seeds; and the attitude within 3″ per axis from 120 s, within 2″ from 300 s.
//
// Every axis also carries the trackers' slowly varying error (the simulator's 1″ per axis each,
// periods of 1–10 minutes), which pairs within a few minutes do not average: the bound adds that
// floor, √2 · 1″, in quadrature (the pooled figure is printed against σ1/√N alone).
#include "accuracy_common.hpp"

#include "pipeline/replay.hpp"

using namespace orientd;
using namespace orientd::accuracy;

TEST(LambdaStartup, FollowsTheDataFromTheFirstPair) {
  const std::array<int, 3> checkpoints = {30, 100, 300};
  std::array<Vec3, 3> sq{};
  for (auto& v : sq) v = Vec3::Zero();
  Vec3 sigma1 = Vec3::Zero();
  Vec3 att_120 = Vec3::Zero(), att_300 = Vec3::Zero();
  for (const auto seed : kSeeds) {
    auto spec = orbital(seed, 600);
    spec.lambda_ground_error_arcsec = 60.0 / std::sqrt(3.0);
    const auto d = sim::generate(spec);
    // One pair's 1σ per st1 axis from the configured tracker accuracies (as the estimator does).
    const Mat3 st1_from_st2 = d.true_lambda.toRotationMatrix().transpose();
    const Vec3 s = d.config.tracker.sigma_rad;
    sigma1 = (s.cwiseAbs2() + st1_from_st2.cwiseAbs2() * s.cwiseAbs2()).cwiseSqrt() * kArcsecPerRad;
    auto est = make_estimator(d.config);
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
  for (std::size_t k = 0; k < checkpoints.size(); ++k) {
    const double n = checkpoints[k];
    const Vec3 rms = (sq[k] / n_seeds).cwiseSqrt();
    const Vec3 allowed = sigma1 / std::sqrt(n);
    std::printf("N=%3.0f  Λ error pooled %6.2f %6.2f %6.2f ″   σ1/√N %6.2f %6.2f %6.2f ″\n", n, rms[0], rms[1], rms[2],
                allowed[0], allowed[1], allowed[2]);
    for (int a = 0; a < 3; ++a) {
      const double floor = std::sqrt(2.0) * sim::ScenarioSpec{}.tracker_lf_sigma_arcsec;  // both trackers' slow error
      EXPECT_LE(rms[a], 1.5 * std::hypot(allowed[a], floor)) << "N=" << n << " axis " << a;
    }
  }
  att_120 = (att_120 / n_seeds).cwiseSqrt();
  att_300 = (att_300 / n_seeds).cwiseSqrt();
  std::printf("attitude 120–300 s %6.2f %6.2f %6.2f ″   from 300 s %6.2f %6.2f %6.2f ″ (60″ ground Λ error)\n", att_120[0],
              att_120[1], att_120[2], att_300[0], att_300[1], att_300[2]);
  expect_within(att_120, 3.0, "attitude from 120 s");
  expect_within(att_300, 2.0, "attitude from 300 s");
}
