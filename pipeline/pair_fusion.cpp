#include "pipeline/pair_fusion.hpp"

namespace orientd {

FusedAttitude fuse_pair(const Quat& q1, const Quat& q2, const Quat& lambda, const Vec3& sigma1,
                        const Vec3& sigma2, const Vec3& lambda_sigma) {
  const Mat3 b = lambda.toRotationMatrix();  // v_st2 = B v_st1
  const Quat f_alpha = q2.conjugate() * q1 * lambda.conjugate();
  const Vec3 alpha = log_rotvec(f_alpha);
  const Vec3 w1 = sigma1.cwiseInverse().cwiseAbs2();
  const Vec3 w2 = sigma2.cwiseInverse().cwiseAbs2();
  const Mat3 info = Mat3(w1.asDiagonal()) + b.transpose() * w2.asDiagonal() * b;
  const Mat3 cov1 = info.inverse();
  const Vec3 xi1 = -cov1 * (b.transpose() * (w2.asDiagonal() * alpha));
  FusedAttitude out;
  out.q_inertial_from_st1 = (q1 * exp_rotvec(xi1)).normalized();
  out.sigma_st1_rad = cov1.diagonal().cwiseSqrt();
  // α carries both trackers' noise and Λ's own error (st1 axes, right perturbation: B·δ in st2).
  const Mat3 c_alpha = Mat3(sigma2.cwiseAbs2().asDiagonal()) +
                       b * (sigma1.cwiseAbs2() + lambda_sigma.cwiseAbs2()).asDiagonal() * b.transpose();
  out.mahalanobis2 = alpha.dot(c_alpha.inverse() * alpha);
  return out;
}

FusedAttitude single_from_tracker2(const Quat& q2, const Quat& lambda, const Vec3& sigma2) {
  const Mat3 b = lambda.toRotationMatrix();
  FusedAttitude out;
  out.q_inertial_from_st1 = (q2 * lambda).normalized();
  const Mat3 c1 = b.transpose() * sigma2.cwiseAbs2().asDiagonal() * b;
  out.sigma_st1_rad = c1.diagonal().cwiseSqrt();
  return out;
}

}  // namespace orientd
