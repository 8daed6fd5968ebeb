// The truth's attitude integration (sim/trajectory.cpp), against an exact solution and a fine
// midpoint reference: the accuracy tests measure the estimator against it, so its own error must
// be far below an arcsecond's thousandth.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/trajectory.hpp"

using namespace orientd;
using namespace orientd::sim;

namespace {

double angle_arcsec(const Quat& a, const Quat& b) { return log_rotvec(a.conjugate() * b).norm() * kArcsecPerRad; }

// Many midpoint sub-steps: second order, so 200 per 10 ms leave about 1e-5″ after 10 s here.
Quat midpoint_reference(const RateProfile& p, Quat q, double t0, double dt, int n) {
  const double h = dt / static_cast<double>(n);
  for (int i = 0; i < n; ++i) q = q * exp_rotvec(p.omega_body_rad_s(t0 + (i + 0.5) * h) * h);
  return q.normalized();
}

}  // namespace

TEST(Trajectory, ConstantRateIsOneExactRotation) {
  RateProfile p;
  p.base_rad_s = Vec3(0.3, -0.2, 0.4).normalized() * (2.0 * kRadPerDeg);
  const Quat q0 = exp_rotvec(Vec3(0.1, 0.7, -0.2));
  const Truth truth(p, q0, 60.0, 700.0);
  for (double t : {0.0, 1.0 / 700.0, 10.0, 33.3333, 59.9}) {
    const Quat exact = q0 * exp_rotvec(p.base_rad_s * t);
    EXPECT_LT(angle_arcsec(truth.q_at(t), exact), 1e-4) << "t " << t;
  }
}

// Coning (two axes at 1 Hz in quadrature, 5 °/s): the motion whose non-commuting rates a
// one-point rule gets wrong. Stored at 100 Hz, so the step's own error shows: measured 4.7e-5″
// for this step, 1.0″ for one midpoint per step, 1.7″ with the Magnus cross term's sign reversed.
TEST(Trajectory, ConingIsFollowedToTheRoundOffFloor) {
  RateProfile p;
  const double a = 5.0 * kRadPerDeg;
  p.jitter.push_back({Vec3(a, 0, 0), 1.0, 0.0});
  p.jitter.push_back({Vec3(0, a, 0), 1.0, 0.5 * kPi});
  p.base_rad_s = Vec3(0, 0, 0.01);
  const double hz = 100.0, dt = 1.0 / hz;
  const Truth truth(p, quat_identity(), 10.0, hz);
  Quat ref = quat_identity();
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double t0 = i * dt;
    // Between stored points, q_at integrates from the one before.
    worst = std::max(worst, angle_arcsec(truth.q_at(t0 + 0.4 * dt), midpoint_reference(p, ref, t0, 0.4 * dt, 80)));
    ref = midpoint_reference(p, ref, t0, dt, 200);
    worst = std::max(worst, angle_arcsec(truth.q_at(t0 + dt), ref));
  }
  EXPECT_LT(worst, 1e-3);
  std::printf("coning, 100 Hz steps, 10 s: worst %.2e arcsec against the fine reference\n", worst);
}
