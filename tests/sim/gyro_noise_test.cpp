#include "sim/gyro_noise.hpp"

#include <gtest/gtest.h>

using namespace orientd;

TEST(GyroNoise, GeneratorMatchesItsAutocovariance) {
  const auto p = sim::default_gyro_noise();
  sim::GyroNoiseChannel ch(p, 42);
  const int n = 400000;
  std::vector<double> x(n);
  for (auto& v : x) v = ch.next();
  const auto g = sim::gyro_noise_autocovariance(p, 3);
  for (int lag = 0; lag <= 3; ++lag) {
    double s = 0;
    for (int i = 0; i + lag < n; ++i) s += x[i] * x[i + lag];
    s /= n - lag;
    EXPECT_NEAR(s / g[0], g[lag] / g[0], 0.02) << "lag " << lag;
  }
}

TEST(GyroNoise, SameSeedSameSequence) {
  const auto p = sim::default_gyro_noise();
  sim::GyroNoiseChannel a(p, 7), b(p, 7), c(p, 8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double va = a.next();
    EXPECT_EQ(va, b.next());
    differs |= va != c.next();
  }
  EXPECT_TRUE(differs);
}
