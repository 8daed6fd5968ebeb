#include "pipeline/polyfit.hpp"

#include <algorithm>

namespace orientd {

Vec3 WeightedPoly3::variance_at(double x) const {
  const Eigen::Vector3d phi(1.0, x, x * x);
  return Vec3(phi.dot(normal_inv[0] * phi), phi.dot(normal_inv[1] * phi), phi.dot(normal_inv[2] * phi));
}

WeightedPoly3 fit_poly3_weighted(const double* x, const Vec3* y, const Vec3* w, std::size_t n, int order) {
  WeightedPoly3 out;
  if (n == 0) return out;
  order = std::clamp(order, 0, std::min(2, static_cast<int>(n) - 1));
  out.poly.order = order;
  const int m = order + 1;
  for (int a = 0; a < 3; ++a) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d aty = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d b(1.0, x[i], x[i] * x[i]);
      ata.topLeftCorner(m, m) += w[i][a] * b.head(m) * b.head(m).transpose();
      aty.head(m) += w[i][a] * y[i][a] * b.head(m);
    }
    Eigen::Matrix3d inv = Eigen::Matrix3d::Zero();
    inv.topLeftCorner(m, m) = ata.topLeftCorner(m, m).inverse();
    const Eigen::Vector3d coef = inv * aty;
    for (int r = 0; r < m; ++r) out.poly.c[r][a] = coef[r];
    out.normal_inv[a] = inv;
  }
  return out;
}

}  // namespace orientd
