#include "pipeline/gyro_history.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {
const Duration kExtrapolation = Duration::from_ms(8);
Timestamp sample_time(int k) { return Timestamp::from_ns(std::llround(k * 1e9 / 700.0)); }
}  // namespace

TEST(GyroHistory, DeltaMatchesConstantRateRotationAndInterpolates) {
  GyroHistory h(4000);
  const Vec3 w = Vec3(0.5, -0.3, 1.0) * kRadPerDeg;
  for (int k = 0; k < 2800; ++k) h.push(sample_time(k), w, {1.0, 2.0, 3.0});
  const Timestamp a = Timestamp::from_ns(500'000'123), b = Timestamp::from_ns(3'700'000'000);
  const auto d = h.delta(a, b, kExtrapolation, w);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_between(*d, exp_rotvec(w * (b - a).to_seconds())) * kArcsecPerRad, 1e-6);
  EXPECT_FALSE(h.delta(Timestamp::from_ns(-5), b, kExtrapolation, w));
  const auto s0 = h.signal_at(Timestamp::from_ns(0)), s1 = h.signal_at(Timestamp::from_ns(1'000'000'000));
  ASSERT_TRUE(s0 && s1);
  EXPECT_EQ(s1->count - s0->count, 700u);
  EXPECT_DOUBLE_EQ((s1->u_sum[2] - s0->u_sum[2]) / 700.0, 3.0);
}

TEST(GyroHistory, ExtrapolatesAtTheGivenRateAndOnlySoFar) {
  GyroHistory h(4000);
  const Vec3 raw = Vec3(3.0, 0, 0) * kRadPerDeg;  // a noisy last sample
  const Vec3 filtered = Vec3(0.1, 0, 0) * kRadPerDeg;
  for (int k = 0; k < 700; ++k) h.push(sample_time(k), k == 699 ? raw : filtered, {0, 0, 0});
  const Timestamp last = sample_time(699), t = last + Duration::from_ms(4);
  const auto d = h.delta(last, t, kExtrapolation, filtered);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_between(*d, exp_rotvec(filtered * 0.004)) * kArcsecPerRad, 1e-6);
  EXPECT_FALSE(h.delta(last, last + Duration::from_ms(9), kExtrapolation, filtered));  // too far past the data
  EXPECT_TRUE(h.cumulative_at(last + Duration::from_ms(9), filtered));                 // exists, not trusted
}

TEST(GyroHistory, NoCleanPathAcrossAGap) {
  GyroHistory h(4000);
  const Vec3 w = Vec3(0, 0.2, 0) * kRadPerDeg;
  for (int k = 0; k < 700; ++k) h.push(sample_time(k), w, {0, 0, 0});
  // Samples 700..709 are missing (a 14 ms gap): the next one is pushed as following a gap and the
  // interval is bridged at the given rate.
  for (int k = 710; k < 1400; ++k) h.push(sample_time(k), w, {0, 0, 0}, k == 710, w);
  EXPECT_EQ(h.gaps(), 1u);
  const Timestamp before = sample_time(600), in_gap = sample_time(705), after = sample_time(800);
  EXPECT_TRUE(h.clean(before, sample_time(699), kExtrapolation));
  EXPECT_TRUE(h.clean(sample_time(710), after, kExtrapolation));
  EXPECT_FALSE(h.clean(before, after, kExtrapolation));
  EXPECT_FALSE(h.clean(before, in_gap, kExtrapolation));
  EXPECT_FALSE(h.clean(in_gap, after, kExtrapolation));
  EXPECT_FALSE(h.delta(before, after, kExtrapolation, w));
  // The bridge itself is exact for a constant rate, so the (untrusted) path is continuous.
  const auto a = h.cumulative_at(before, w), b = h.cumulative_at(after, w);
  ASSERT_TRUE(a && b);
  EXPECT_LT(angle_between(a->conjugate() * *b, exp_rotvec(w * (after - before).to_seconds())) * kArcsecPerRad, 1e-6);
  const auto s = h.signal_at(after);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->gap_time, sample_time(710) - sample_time(699));
}

TEST(GyroHistory, TheMeanSignalInterpolatesLostSamples) {
  // A signal ramping by 1 per sample, samples 300..303 lost: the mean over the second is the
  // ramp's, as if none were lost (calibration then need not drop the interval).
  GyroHistory h(4000);
  for (int k = 0; k < 700; ++k) {
    if (k >= 300 && k < 304) continue;
    const double u = static_cast<double>(k);
    h.push(sample_time(k), Vec3::Zero(), {u, 2.0 * u, 5.0}, k == 304, Vec3::Zero(), 4);
  }
  const auto s = h.signal_at(sample_time(699));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->count, 700u);
  EXPECT_DOUBLE_EQ(s->u_sum[0] / 700.0, 349.5);
  EXPECT_DOUBLE_EQ(s->u_sum[1] / 700.0, 699.0);
  EXPECT_DOUBLE_EQ(s->u_sum[2] / 700.0, 5.0);
  EXPECT_EQ(s->gap_time, sample_time(304) - sample_time(299));
}

TEST(GyroHistory, OldEntriesFallOutOfTheRing) {
  GyroHistory h(100);
  for (int k = 0; k < 1000; ++k) h.push(Timestamp::from_ns(k * 1'000'000LL), Vec3::Zero(), {0, 0, 0});
  EXPECT_FALSE(h.cumulative_at(Timestamp::from_ns(800'000'000), Vec3::Zero()));
  EXPECT_TRUE(h.cumulative_at(Timestamp::from_ns(950'000'000), Vec3::Zero()));
}
