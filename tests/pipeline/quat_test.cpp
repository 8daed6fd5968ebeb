#include "pipeline/quat.hpp"

#include <gtest/gtest.h>

#include "sim/rng.hpp"

using namespace orientd;

namespace {
Vec3 random_vec(sim::Rng& r, double scale) { return sim::normal_vec3(r) * scale; }
}  // namespace

TEST(Quat, ConventionRotatesFromNamedFrameIntoInertial) {
  // 90° about Z: body X should appear along inertial Y.
  const Quat q = exp_rotvec(Vec3::UnitZ() * (kPi / 2));
  const Vec3 v = q * Vec3::UnitX();
  EXPECT_NEAR(v.y(), 1.0, 1e-15);
  EXPECT_NEAR(q.toRotationMatrix()(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(q.w(), std::cos(kPi / 4), 1e-15);  // scalar first through quat_wxyz / Eigen ctor
}

TEST(Quat, ExpLogRoundTripAllScales) {
  sim::Rng r(3);
  for (double scale : {1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.1, 1.0, 3.0}) {
    for (int i = 0; i < 200; ++i) {
      Vec3 v = random_vec(r, scale);
      if (v.norm() > 3.1) v *= 3.1 / v.norm();
      const Quat q = exp_rotvec(v);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15);
      const Vec3 back = log_rotvec(q);
      EXPECT_LT((back - v).norm(), 1e-15 + 1e-13 * v.norm()) << "scale " << scale;
      // exp(log(q)) == q
      EXPECT_LT(angle_between(exp_rotvec(log_rotvec(q)), q), 1e-14);
    }
  }
}

TEST(Quat, SmallAngleBranchesAreContinuous) {
  for (double a : {0.99e-4, 1.0e-4, 1.01e-4}) {
    const Vec3 v = Vec3(1, 2, 3).normalized() * a;
    const Quat q = exp_rotvec(v);
    const double s = std::sin(a / 2) / a;
    EXPECT_NEAR(q.x(), s * v.x(), 1e-19);
    EXPECT_NEAR(q.w(), std::cos(a / 2), 3e-16);
  }
  for (double s : {0.9e-8, 1.1e-8}) {  // log's branch at |u| = 1e-8
    const Quat q(std::sqrt(1 - s * s), s, 0, 0);
    EXPECT_NEAR(log_rotvec(q).x(), 2 * std::asin(s), 1e-22);
  }
}

TEST(Quat, NegatedQuaternionIsTheSameRotation) {
  sim::Rng r(5);
  for (int i = 0; i < 100; ++i) {
    const Quat q = exp_rotvec(random_vec(r, 1.0));
    const Quat m(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT(angle_between(q, m), 1e-15);
    EXPECT_LT((log_rotvec(q) - log_rotvec(m)).norm(), 1e-14);
    EXPECT_GE(align_hemisphere(m, q).coeffs().dot(q.coeffs()), 0.0);
    const Vec3 v = random_vec(r, 1.0);
    EXPECT_LT(((q * v) - (m * v)).norm(), 1e-14);
  }
}

TEST(Quat, IntegrationKeepsUnitNormAndMatchesClosedForm) {
  Quat q = quat_identity();
  const Vec3 w = Vec3(0.3, -0.2, 0.5) * kRadPerDeg;
  for (int i = 0; i < 700 * 100; ++i) {
    q = integrate_body_rate(q, w, 1.0 / 700.0);
    ASSERT_NEAR(q.norm(), 1.0, 1e-15);
  }
  // Constant rate: closed form exp(w·t).
  EXPECT_LT(angle_between(q, exp_rotvec(w * 100.0)) * kArcsecPerRad, 1e-6);
}

TEST(Quat, UnitCheckRejectsNonFiniteAndNonUnit) {
  EXPECT_TRUE(is_unit_quaternion(quat_identity(), 1e-9));
  EXPECT_FALSE(is_unit_quaternion(Quat(1.001, 0, 0, 0), 1e-6));
  EXPECT_FALSE(is_unit_quaternion(Quat(std::nan(""), 0, 0, 0), 1.0));
  EXPECT_FALSE(is_unit_quaternion(Quat(INFINITY, 0, 0, 0), 1.0));
}
