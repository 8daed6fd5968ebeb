// Rate-sensor gaps during orbital flight (from one missing sample's worth to 10 s), 5 seeds: no
// output trusts a gyro path across the gap, the tracker prediction carries on, and every output
// whose gyro path crosses the gap is flagged gyro-degraded. The gap tests run both kinds: the
// joint kind (the paper's) and the kalman kind (the shipped default).
#include <map>

#include "accuracy_common.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

constexpr double kGapStart = 300.0;

sim::ScenarioSpec with_gap(std::uint64_t seed, double length_s, const std::string& kind = "joint") {
  auto s = orbital(seed, 600);
  s.base_config.kind = kind;
  if (length_s > 0) s.gyro_gaps.push_back({kGapStart, length_s});
  return s;
}

// Outputs from just after the samples stop (the feed cutoff plus the extrapolation limit) until
// a tracker epoch exposed after the gap has arrived (1 s later) use a gyro path across the gap.
void expect_flagged(const sim::ScenarioRun& r, double length_s) {
  const auto& cfg = r.data.config;
  const Timestamp from = Timestamp{} + Duration::from_seconds(kGapStart) + r.data.feed.cutoff + cfg.gyro.max_extrapolation +
                         Duration::from_ms(2);
  const Timestamp until = Timestamp{} + Duration::from_seconds(kGapStart + length_s + 1.0);
  std::size_t affected = 0, flagged = 0, gyro_source = 0;
  for (const auto& o : r.outputs) {
    if (o.t < from || o.t > until) continue;
    ++affected;
    flagged += (o.flags & kFlagGyroDegraded) != 0;
    gyro_source += o.source == OutputSource::kGyro;
  }
  EXPECT_GT(affected, 0u);
  EXPECT_EQ(flagged, affected) << "gap " << length_s << " s: outputs after it not flagged";
  EXPECT_EQ(gyro_source, 0u) << "gap " << length_s << " s: the prediction must carry the output";
  EXPECT_GT(r.counters.gyro_gaps, 0u);
  EXPECT_GE(r.counters.outputs_gyro_degraded, flagged);
}

// The 600 s run without a gap, per kind, once per test binary.
const Pooled& nominal(const std::string& kind) {
  static std::map<std::string, Pooled> runs;
  auto it = runs.find(kind);
  if (it == runs.end())
    it = runs.emplace(kind, pooled(kind + " orbital 600 s (nominal for gaps)", [&](std::uint64_t s) { return with_gap(s, 0, kind); },
                                   "all", 120)).first;
  return it->second;
}

class Gaps : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Gaps, ShortGapsStayNominal) {
  const std::string kind = GetParam();
  const Pooled& nom = nominal(kind);
  for (const double length : {10.0 / 700.0, 0.05, 0.2, 1.0}) {
    const std::string what = kind + " gap " + std::to_string(length).substr(0, 5) + " s, gap+30 s";
    const auto p = pooled(what, [&](std::uint64_t s) { return with_gap(s, length, kind); }, "gap+30s", 120,
                          [&](const sim::ScenarioRun& r) { expect_flagged(r, length); });
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(p.attitude_arcsec[a], 2.0 * nom.attitude_arcsec[a]) << what << " axis " << a;
      EXPECT_LE(p.rate_arcsec_s[a], 2.0 * nom.rate_arcsec_s[a]) << what << " axis " << a;
    }
  }
}

TEST_P(Gaps, TenSecondGap) {
  const std::string kind = GetParam();
  const auto during = pooled(kind + " gap 10 s, gap+30 s", [&](std::uint64_t s) { return with_gap(s, 10.0, kind); }, "gap+30s", 120,
                             [](const sim::ScenarioRun& r) {
                               expect_flagged(r, 10.0);
                               EXPECT_LE(sim::find_phase(r.eval, "gap+30s").attitude_arcsec.max[3], 30.0);
                             });
  expect_within(during.attitude_arcsec, 30.0, kind + ": during and after a 10 s gap");
  const auto after = pooled(kind + " gap 10 s, from 30 s after", [&](std::uint64_t s) { return with_gap(s, 10.0, kind); }, "aftergap", 120);
  for (int a = 0; a < 3; ++a) EXPECT_LE(after.attitude_arcsec[a], 2.0 * nominal(kind).attitude_arcsec[a]) << kind << " axis " << a;
}

INSTANTIATE_TEST_SUITE_P(BothKinds, Gaps, ::testing::Values(std::string("joint"), std::string("kalman")),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// The joint kind's rate filters (the kalman kind's: accuracy_kalman_test's LostRateSensorSamples).
TEST(GapsJoint, LostSamplesCostTheRateAndItsOneSigmaSaysSo) {
  const Pooled& nominal_joint = nominal("joint");
  // 1 % and 5 % of the samples lost at random (about 7 and 35 gaps a second). A lost sample
  // leaves its share of the anti-persistent noise uncancelled: the rate sensors' noise model
  // alone puts a 1 s mean 17.0 and 32.1 ″/s off (11.2 with none lost; one channel, 600 s). The
  // attitude does not move (the trackers carry it, the gaps are bridged); the rate is held near
  // that floor, and its stated 1σ grows with the samples lost in the window (RateEstimate::
  // lost_var_*), so the rate NEES stays consistent. Before the filters accounted for them the
  // lines' extra noise tripped the switch on 12 % of the outputs (rate 22–24 and 59–63 ″/s,
  // NEES 8.4 and 39; seeds 1–3, 300 s).
  for (const double lost : {0.01, 0.05}) {
    const auto what = std::to_string(static_cast<int>(lost * 100)) + " % of samples lost";
    NeesPool nees;
    const auto p = pooled(what, [&](std::uint64_t s) {
      auto spec = with_gap(s, 0);
      spec.gyro_missing_probability = lost;
      return spec;
    }, "all", 120, [&](const sim::ScenarioRun& r) {
      EXPECT_GT(r.counters.gyro_gaps, static_cast<std::uint64_t>(lost * 700 * 600 * 0.8)) << what;
      nees.collect("all", 120)(r);
    });
    nees.expect_consistent(what);
    for (int a = 0; a < 3; ++a) EXPECT_LE(p.attitude_arcsec[a], 1.1 * nominal_joint.attitude_arcsec[a]) << what << " axis " << a;
    expect_within(p.rate_arcsec_s, lost < 0.02 ? 21.0 : 42.0, what + ": rate (noise-model floor 17.0 / 32.1 ″/s)");
  }
}
