// The evaluator leaves out outputs without a source (start-up identity quaternions; a live
// recording evaluated without --skip gave 52 798″ from them), counts them, and says "nothing to
// plot" when no output is left instead of blaming gnuplot.
#include "sim/evaluate.hpp"

#include <gtest/gtest.h>

#include "pipeline/quat.hpp"

using namespace orientd;

namespace {
const Quat kTruthQ = exp_rotvec(Vec3(0.3, -0.2, 1.1));
std::vector<io::TruthSample> truth_rows(int n) {
  std::vector<io::TruthSample> t;
  for (int j = 0; j < n; ++j) t.push_back({Timestamp::from_ns(j * 100'000'000LL), kTruthQ, Vec3::Zero()});
  return t;
}
EstimatorOutput output(int j, OutputSource src, const Quat& q) {
  EstimatorOutput o;
  o.t = Timestamp::from_ns(j * 100'000'000LL);
  o.source = src;
  o.q_inertial_from_body = q;
  return o;
}
}  // namespace

TEST(Evaluate, OutputsWithoutASourceAreCountedNotJudged) {
  const auto truth = truth_rows(4);
  const Quat off = kTruthQ * exp_rotvec(Vec3(2.0 * kRadPerArcsec, 0, 0));  // 2″ about x
  const std::vector<EstimatorOutput> out = {output(0, OutputSource::kNone, quat_identity()),
                                            output(1, OutputSource::kNone, quat_identity()),
                                            output(2, OutputSource::kPredict, off), output(3, OutputSource::kGyro, off)};
  const auto r = sim::evaluate(truth, out, {}, Timestamp{});
  EXPECT_EQ(r.matched, 4u);
  EXPECT_TRUE(r.covers());
  EXPECT_EQ(r.no_source, 2u);
  const auto& all = sim::find_phase(r, "all");
  EXPECT_EQ(all.count, 2u);
  EXPECT_NEAR(all.attitude_arcsec.rms[0], 2.0, 1e-6);
  EXPECT_LT(all.attitude_arcsec.max[3], 2.001);
  EXPECT_EQ(r.series.size(), 2u);
  EXPECT_NE(sim::format_report(r).find("no source 2"), std::string::npos);
}

TEST(Evaluate, NothingToPlotIsSaidAsSuch) {
  const auto truth = truth_rows(2);
  const auto r = sim::evaluate(truth, {output(0, OutputSource::kNone, quat_identity())}, {}, Timestamp{});
  const std::string e = sim::plot_series(r, ::testing::TempDir() + "/nothing.png", "t");
  EXPECT_NE(e.find("nothing to plot"), std::string::npos) << e;
  EXPECT_EQ(e.find("gnuplot"), std::string::npos) << e;
}
