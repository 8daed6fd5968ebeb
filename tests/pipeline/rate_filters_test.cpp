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

TEST(RateFilters, LostSamplesAreCountedWithTheirUncancelledNoise) {
  // 2000 samples, 1 in 100 lost (those at k % 100 == 50): the 1 s window ending at the newest
  // holds 693 of 700. Each lost sample's noise would have been cancelled by its neighbours; its
  // share in the mean of those present is σ/n, so the mean's variance grows by L·σ²/n². The line
  // at t weighs a sample near t about 4/n and one at the far end about −2/n: a lost sample
  // costs it more near t.
  RateFilterConfig cfg;
  RateFilterBank b(cfg, 4096);
  std::uint32_t lost = 0;
  for (int k = 0; k < 2000; ++k) {
    if (k % 100 == 50) {
      ++lost;
      continue;
    }
    b.push({ts(k), Vec3::Zero(), lost});
    lost = 0;
  }
  const auto e = b.evaluate(ts(1999));
  ASSERT_EQ(e.samples, 693u);
  EXPECT_EQ(e.lost, 7u);
  const double s2 = cfg.sample_sigma_rad_s * cfg.sample_sigma_rad_s;
  EXPECT_NEAR(e.lost_var_mean, 7.0 * s2 / (693.0 * 693.0), 1e-12 * s2);
  EXPECT_GT(e.lost_var_lsq, 2.0 * e.lost_var_mean);  // the line's end weights are larger
  EXPECT_EQ(e.lost_var_chosen(0), e.lost_var_mean);  // not changing: the mean is the estimate
  // None lost: nothing added.
  const auto clean = fill(cfg, 2000, Vec3::Zero(), Vec3::Zero()).evaluate(ts(1999));
  EXPECT_EQ(clean.lost, 0u);
  EXPECT_EQ(clean.lost_var_lsq, 0.0);
  // A lost sample just before the window's first one is outside the window: not counted.
  RateFilterBank edge(cfg, 4096);
  for (int k = 0; k < 1400; ++k)
    if (k != 699) edge.push({ts(k), Vec3::Zero(), k == 700 ? 1u : 0u});
  EXPECT_EQ(edge.evaluate(ts(1399)).lost, 0u);
  EXPECT_EQ(edge.evaluate(ts(1398)).lost, 1u);
}

TEST(RateFilters, LostSamplesWidenTheSwitchThreshold) {
  // A line fit through samples with many lost is noisier than σ(lsq): with 5 % lost the switch's
  // Δ grows, so noise alone does not make it pick the noisier filter (c). Here a difference of
  // 95 ″/s between line and mean (Δ is 85.8 ″/s without losses) is not taken for a change.
  RateFilterConfig cfg;
  RateFilterBank b(cfg, 4096);
  const double step = 95.0 * kRadPerArcsec / 0.5;  // slope of the deviation, rad/s per s
  std::uint32_t lost = 0;
  for (int k = 0; k < 1400; ++k) {
    if (k % 20 == 10) {
      ++lost;
      continue;
    }
    // A line whose value at t differs from the window mean by ≈ 95 ″/s (slope·T/2).
    const double dt = (ts(k) - ts(1399)).to_seconds();
    b.push({ts(k), Vec3(step * (dt + 0.5), 0.0, 0.0), lost});
    lost = 0;
  }
  const auto e = b.evaluate(ts(1399));
  EXPECT_GT((e.lsq_rad_s - e.mean_rad_s).norm(), 90.0 * kRadPerArcsec);
  EXPECT_EQ(e.changing_axes, 0u);
  RateFilterBank clean(cfg, 4096);
  for (int k = 0; k < 1400; ++k) clean.push({ts(k), Vec3(step * ((ts(k) - ts(1399)).to_seconds() + 0.5), 0.0, 0.0)});
  EXPECT_EQ(clean.evaluate(ts(1399)).changing_axes, 7u);
}
