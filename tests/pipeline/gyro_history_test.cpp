#include "pipeline/gyro_history.hpp"

#include <gtest/gtest.h>

using namespace orientd;

TEST(GyroHistory, DeltaMatchesConstantRateRotationAndInterpolates) {
  GyroHistory h(4000);
  const Vec3 w = Vec3(0.5, -0.3, 1.0) * kRadPerDeg;
  for (int k = 0; k < 2800; ++k)
    h.push(Timestamp::from_ns(std::llround(k * 1e9 / 700.0)), w, {1.0, 2.0, 3.0});
  const Timestamp a = Timestamp::from_ns(500'000'123), b = Timestamp::from_ns(3'700'000'000);
  const auto d = h.delta(a, b);
  ASSERT_TRUE(d);
  EXPECT_LT(angle_between(*d, exp_rotvec(w * (b - a).to_seconds())) * kArcsecPerRad, 1e-6);
  EXPECT_FALSE(h.delta(Timestamp::from_ns(-5), b));
  const auto s0 = h.signal_at(Timestamp::from_ns(0)), s1 = h.signal_at(Timestamp::from_ns(1'000'000'000));
  ASSERT_TRUE(s0 && s1);
  EXPECT_EQ(s1->count - s0->count, 700u);
  EXPECT_DOUBLE_EQ((s1->u_sum[2] - s0->u_sum[2]) / 700.0, 3.0);
}

TEST(GyroHistory, OldEntriesFallOutOfTheRing) {
  GyroHistory h(100);
  for (int k = 0; k < 1000; ++k) h.push(Timestamp::from_ns(k * 1'000'000LL), Vec3::Zero(), {0, 0, 0});
  EXPECT_FALSE(h.cumulative_at(Timestamp::from_ns(800'000'000)));
  EXPECT_TRUE(h.cumulative_at(Timestamp::from_ns(950'000'000)));
}
