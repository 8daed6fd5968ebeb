// Least-squares polynomial of order 0..2 through up to a few dozen points, per axis of a Vec3.
#pragma once

#include <array>
#include <cstddef>

#include "pipeline/quat.hpp"

namespace orientd {

struct Poly3 {
  int order = 0;
  Vec3 c[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // value = c0 + c1·x + c2·x²
  Vec3 eval(double x) const { return c[0] + x * (c[1] + x * c[2]); }
};

// Weighted least squares, each axis on its own: point i of axis a has weight w_i[a] (1/σ²);
// order ≤ n − 1 (reduced automatically); x centred or small (seconds from the newest point).
// Also returns, per axis, the inverse normal matrix (ΦᵀWΦ)⁻¹ (top-left (order+1)² block), from
// which the variance of the fitted value at x is φ(x)ᵀ(ΦᵀWΦ)⁻¹φ(x), φ = (1, x, x²).
struct WeightedPoly3 {
  Poly3 poly;
  std::array<Eigen::Matrix3d, 3> normal_inv{};
  Vec3 variance_at(double x) const;
};
WeightedPoly3 fit_poly3_weighted(const double* x, const Vec3* y, const Vec3* w, std::size_t n, int order);

}  // namespace orientd
