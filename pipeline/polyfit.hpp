// Least-squares polynomial of order 0..2 through up to a few dozen points, per axis of a Vec3.
#pragma once

#include <cstddef>

#include "pipeline/quat.hpp"

namespace orientd {

struct Poly3 {
  int order = 0;
  Vec3 c[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // value = c0 + c1·x + c2·x²
  Vec3 eval(double x) const { return c[0] + x * (c[1] + x * c[2]); }
};

// Fits y_i(x_i), i < n, with order ≤ n − 1 (reduced automatically). x should be centred or
// small (seconds from the newest point) for conditioning.
Poly3 fit_poly3(const double* x, const Vec3* y, std::size_t n, int order);

}  // namespace orientd
