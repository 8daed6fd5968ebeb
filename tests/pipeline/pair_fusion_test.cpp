#include "pipeline/pair_fusion.hpp"

#include <gtest/gtest.h>

#include "sim/rng.hpp"

using namespace orientd;

namespace {

struct Errors {
  Vec3 fused = Vec3::Zero(), t1 = Vec3::Zero(), t2 = Vec3::Zero();
};

// Per-axis RMS errors (″, st1 axes) of fused and single trackers at boresight angle gamma.
Errors run(double gamma_deg, int n, std::uint64_t seed) {
  sim::Rng r(seed);
  const Quat q_st1_from_st2 = exp_rotvec(Vec3::UnitX() * (gamma_deg * kRadPerDeg));
  const Quat lambda = q_st1_from_st2.conjugate();
  const Vec3 sigma = Vec3(2, 2, 20) * kRadPerArcsec;
  Errors e;
  for (int i = 0; i < n; ++i) {
    const Quat truth = exp_rotvec(sim::normal_vec3(r));
    auto noisy = [&](const Quat& q) {
      return (q * exp_rotvec(sigma.cwiseProduct(sim::normal_vec3(r)))).normalized();
    };
    const Quat q1 = noisy(truth);
    const Quat q2 = noisy(truth * q_st1_from_st2);
    const auto f = fuse_pair(q1, q2, lambda, sigma, sigma);
    const auto s2 = single_from_tracker2(q2, lambda, sigma);
    e.fused += error_rotvec(truth, f.q_inertial_from_st1).cwiseAbs2();
    e.t1 += error_rotvec(truth, q1).cwiseAbs2();
    e.t2 += error_rotvec(truth, s2.q_inertial_from_st1).cwiseAbs2();
  }
  auto rms = [&](const Vec3& s) { return Vec3((s / n).cwiseSqrt() * kArcsecPerRad); };
  return {rms(e.fused), rms(e.t1), rms(e.t2)};
}

}  // namespace

TEST(PairFusion, SignOfCorrectionMakesFusedBetterThanEitherTracker) {
  const Errors e = run(90.0, 20000, 1);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(e.fused[a], e.t1[a]) << "axis " << a;
    EXPECT_LT(e.fused[a], e.t2[a]) << "axis " << a;
    EXPECT_LE(e.fused[a], 2.2) << "axis " << a;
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
    const Errors e = run(g, 5000, 2);
    EXPECT_LT(e.fused.z(), prev) << g;
    prev = e.fused.z();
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
