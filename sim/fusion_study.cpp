#include "sim/fusion_study.hpp"

#include "pipeline/pair_fusion.hpp"
#include "sim/tracker_model.hpp"

namespace orientd::sim {

FusionStudy fusion_vs_angle(double angle_deg, int samples, std::uint64_t seed) {
  Rng r(seed);
  const Quat st1_from_st2 = q_st1_from_st2(angle_deg);
  const Quat lambda = st1_from_st2.conjugate();
  const Vec3 sigma = Vec3(2, 2, 20) * kRadPerArcsec;
  Vec3 ef = Vec3::Zero(), e1 = Vec3::Zero(), e2 = Vec3::Zero();
  for (int i = 0; i < samples; ++i) {
    const Quat truth = exp_rotvec(Vec3::UnitY() * r.uniform(0, 2 * kPi));
    const Quat q1 = measure_tracker(truth, sigma, r);
    const Quat q2 = measure_tracker(truth * st1_from_st2, sigma, r);
    ef += error_rotvec(truth, fuse_pair(q1, q2, lambda, sigma, sigma).q_inertial_from_st1).cwiseAbs2();
    e1 += error_rotvec(truth, q1).cwiseAbs2();
    e2 += error_rotvec(truth, single_from_tracker2(q2, lambda, sigma).q_inertial_from_st1).cwiseAbs2();
  }
  auto rms = [&](const Vec3& s) { return Vec3((s / samples).cwiseSqrt() * kArcsecPerRad); };
  return {angle_deg, rms(ef), rms(e1), rms(e2)};
}

}  // namespace orientd::sim
