#include "pipeline/polyfit.hpp"

#include <algorithm>

namespace orientd {

Poly3 fit_poly3(const double* x, const Vec3* y, std::size_t n, int order) {
  Poly3 p;
  if (n == 0) return p;
  order = std::clamp(order, 0, std::min(2, static_cast<int>(n) - 1));
  p.order = order;
  const int m = order + 1;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d aty = Eigen::Matrix3d::Zero();  // column a: axis a
  for (std::size_t i = 0; i < n; ++i) {
    const double b[3] = {1.0, x[i], x[i] * x[i]};
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) ata(r, c) += b[r] * b[c];
      aty.row(r) += b[r] * y[i].transpose();
    }
  }
  for (int r = m; r < 3; ++r) ata(r, r) = 1.0;
  const Eigen::Matrix3d coef = ata.ldlt().solve(aty);
  for (int r = 0; r < m; ++r) p.c[r] = coef.row(r).transpose();
  return p;
}

}  // namespace orientd
