// Rate-sensor gaps during orbital flight (from one missing sample's worth to 10 s), 5 seeds: no
// output trusts a gyro path across the gap, the tracker prediction carries on, and every output
// whose gyro path crosses the gap is flagged gyro-degraded.
#include "accuracy_common.hpp"

using namespace orientd;
using namespace orientd::accuracy;

namespace {

constexpr double kGapStart = 300.0;

sim::ScenarioSpec with_gap(std::uint64_t seed, double length_s) {
  auto s = orbital(seed, 600);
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

class Gaps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nominal_ = new Pooled(pooled("orbital 600 s (nominal for gaps)", [](std::uint64_t s) { return with_gap(s, 0); }, "all", 120));
  }
  static void TearDownTestSuite() { delete nominal_; }
  static Pooled* nominal_;
};
Pooled* Gaps::nominal_ = nullptr;

}  // namespace

TEST_F(Gaps, ShortGapsStayNominal) {
  for (const double length : {10.0 / 700.0, 0.05, 0.2, 1.0}) {
    const std::string what = "gap " + std::to_string(length).substr(0, 5) + " s, gap+30 s";
    const auto p = pooled(what, [&](std::uint64_t s) { return with_gap(s, length); }, "gap+30s", 120,
                          [&](const sim::ScenarioRun& r) { expect_flagged(r, length); });
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(p.attitude_arcsec[a], 2.0 * nominal_->attitude_arcsec[a]) << what << " axis " << a;
      EXPECT_LE(p.rate_arcsec_s[a], 2.0 * nominal_->rate_arcsec_s[a]) << what << " axis " << a;
    }
  }
}

TEST_F(Gaps, TenSecondGap) {
  const auto during = pooled("gap 10 s, gap+30 s", [](std::uint64_t s) { return with_gap(s, 10.0); }, "gap+30s", 120,
                             [](const sim::ScenarioRun& r) {
                               expect_flagged(r, 10.0);
                               EXPECT_LE(sim::find_phase(r.eval, "gap+30s").attitude_arcsec.max[3], 30.0);
                             });
  expect_within(during.attitude_arcsec, 30.0, "during and after a 10 s gap");
  const auto after = pooled("gap 10 s, from 30 s after", [](std::uint64_t s) { return with_gap(s, 10.0); }, "aftergap", 120);
  for (int a = 0; a < 3; ++a) EXPECT_LE(after.attitude_arcsec[a], 2.0 * nominal_->attitude_arcsec[a]) << a;
}

TEST_F(Gaps, LostSamplesCostTheRateAndItsOneSigmaSaysSo) {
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
    for (int a = 0; a < 3; ++a) EXPECT_LE(p.attitude_arcsec[a], 1.1 * nominal_->attitude_arcsec[a]) << what << " axis " << a;
    expect_within(p.rate_arcsec_s, lost < 0.02 ? 21.0 : 42.0, what + ": rate (noise-model floor 17.0 / 32.1 ″/s)");
  }
}
