#include "pipeline/pair_fusion.hpp"

#include <gtest/gtest.h>

#include "sim/fusion_study.hpp"

using namespace orientd;


TEST(PairFusion, SignOfCorrectionMakesFusedBetterThanEitherTracker) {
  const auto e = sim::fusion_vs_angle(90.0, 20000, 1);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(e.fused_arcsec[a], e.tracker1_arcsec[a]) << "axis " << a;
    EXPECT_LT(e.fused_arcsec[a], e.tracker2_arcsec[a]) << "axis " << a;
    EXPECT_LE(e.fused_arcsec[a], 2.2) << "axis " << a;
  }
}

TEST(PairFusion, FlippedSignWouldBeWorse) {
  // The paper's printed formula (no minus sign) doubles the disagreement instead of removing it.
  const Quat lambda = exp_rotvec(Vec3::UnitX() * (kPi / 2)).conjugate();
  const Quat truth = quat_identity();
  const Quat q1 = exp_rotvec(Vec3(10, 0, 0) * kRadPerArcsec);  // tracker 1 off by 10″ about X
  const Quat q2 = truth * lambda.conjugate();                   // tracker 2 perfect
  const Vec3 s(2, 2, 20);
  const auto f = fuse_pair(q1, q2, lambda, s * kRadPerArcsec, s * kRadPerArcsec);
  // X of st1 is X of st2: equal weights → the correction removes half of the 10″.
  EXPECT_NEAR(error_rotvec(truth, f.q_inertial_from_st1).x() * kArcsecPerRad, 5.0, 0.01);
}

TEST(PairFusion, AlongBoresightAxisImprovesWithAngle) {
  double prev = 1e9;
  for (double g : {10.0, 30.0, 60.0, 90.0}) {
    const auto e = sim::fusion_vs_angle(g, 5000, 2);
    EXPECT_LT(e.fused_arcsec.z(), prev) << g;
    prev = e.fused_arcsec.z();
  }
}

TEST(PairFusion, ConsistencyStatisticFlagsAnOutlier) {
  const Quat lambda = exp_rotvec(Vec3::UnitX() * (kPi / 2)).conjugate();
  const Vec3 s = Vec3(2, 2, 20) * kRadPerArcsec;
  const Quat q2 = lambda.conjugate();
  EXPECT_LT(fuse_pair(quat_identity(), q2, lambda, s, s).mahalanobis2, 1e-12);
  const Quat bad = exp_rotvec(Vec3(300, 0, 0) * kRadPerArcsec);
  EXPECT_GT(fuse_pair(bad, q2, lambda, s, s).mahalanobis2, 36.0);
}
