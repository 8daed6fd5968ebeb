#include "pipeline/rate_filters.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {
constexpr double kHz = 700.0;
Timestamp ts(int k) { return Timestamp::from_ns(std::llround(k * 1e9 / kHz)); }

RateFilterBank fill(const RateFilterConfig& cfg, int n, const Vec3& w0, const Vec3& accel) {
  RateFilterBank b(cfg, 4096);
  for (int k = 0; k < n; ++k) b.push({ts(k), w0 + accel * ts(k).to_seconds()});
  return b;
}
}  // namespace

TEST(RateFilters, ConstantRateIsExactForAllFilters) {
  RateFilterConfig cfg;
  const Vec3 w(0.01, -0.02, 0.03);
  const auto e = fill(cfg, 2000, w, Vec3::Zero()).evaluate(ts(1999));
  EXPECT_LT((e.mean_rad_s - w).norm(), 1e-15);
  EXPECT_LT((e.lsq_rad_s - w).norm(), 1e-14);
  EXPECT_LT((e.ma_lsq_rad_s - w).norm(), 1e-14);
  EXPECT_EQ(e.changing_axes, 0u);
  EXPECT_EQ(e.samples, 700u);
}

TEST(RateFilters, RampMeanLagsLsqDoesNot) {
  RateFilterConfig cfg;
  const Vec3 a(0.001, 0.0, 0.0);  // rad/s² on x only
  const auto b = fill(cfg, 3000, Vec3::Zero(), a);
  const Timestamp t = ts(2999);
  const auto e = b.evaluate(t);
  const double truth = a.x() * t.to_seconds();
  EXPECT_NEAR(e.lsq_rad_s.x(), truth, 1e-12);
  EXPECT_NEAR(e.ma_lsq_rad_s.x(), truth, 1e-12);  // mid-window tags: no lag
  EXPECT_NEAR(truth - e.mean_rad_s.x(), a.x() * 0.5 * (699.0 / kHz), 1e-9);  // lag a·T/2
  // 0.001 rad/s² · 0.5 s = 103″/s lag > 3·28.6″/s: the switch picks filter (c).
  EXPECT_EQ(e.changing_axes, 7u);
  EXPECT_NEAR(e.chosen_rad_s.x(), truth, 1e-12);
}

TEST(RateFilters, PerAxisSwitchIsThePapersRule) {
  RateFilterConfig cfg;
  cfg.switch_mode = RateFilterConfig::Switch::kPerAxis;
  const auto e = fill(cfg, 3000, Vec3::Zero(), Vec3(0.001, 0.0, 0.0)).evaluate(ts(2999));
  EXPECT_EQ(e.changing_axes, 1u);
}

TEST(RateFilters, UsesOnlySamplesUpToT) {
  RateFilterConfig cfg;
  RateFilterBank b(cfg, 4096);
  for (int k = 0; k < 1400; ++k) b.push({ts(k), Vec3::Constant(k < 700 ? 1.0 : 5.0)});
  EXPECT_DOUBLE_EQ(b.evaluate(ts(699)).mean_rad_s.x(), 1.0);
  EXPECT_EQ(b.evaluate(Timestamp::from_ns(-1)).samples, 0u);
}
