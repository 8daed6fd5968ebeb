// Fits the rate-sensor noise model (sim/gyro_noise.hpp) to the paper's Table 1.
//
// Each filter of pipeline/rate_filters is linear in the samples, so its output variance under a
// stationary noise with autocovariance γ is Σ_k γ(k)·c(k), c the autocorrelation of the filter's
// weights. The weights are obtained by feeding unit impulses through the pipeline's own filter
// code. For fixed (d, τ) the three variances enter linearly; a grid over (d, τ) and a small
// non-negative least squares on relative errors give the fit. Prints the best parameters and the
// analytic table; the Monte Carlo check is bench/table1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/paper_tables.hpp"
#include "pipeline/rate_filters.hpp"
#include "sim/gyro_noise.hpp"

using namespace orientd;

namespace {

constexpr double kRate = 700.0;

Timestamp sample_time(int k) { return Timestamp::from_ns(static_cast<std::int64_t>(std::llround(k * 1e9 / kRate))); }

// Weights of filter `which` (0 mean, 1 lsq, 2 ma_lsq) for window T over raw samples.
std::vector<double> filter_weights(int window_ms, int which) {
  RateFilterConfig cfg;
  cfg.window = Duration::from_ms(window_ms);
  const int n = static_cast<int>(std::ceil(kRate * (window_ms + 200) / 1000.0));
  std::vector<double> w(static_cast<std::size_t>(n));
  const Timestamp t_end = sample_time(n - 1);
  for (int i = 0; i < n; ++i) {
    RateFilterBank bank(cfg, static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      RateSample s{sample_time(k), Vec3::Zero()};
      if (k == i) s.omega_rad_s.x() = 1.0;
      bank.push(s);
    }
    const auto e = bank.evaluate(t_end);
    w[i] = which == 0 ? e.mean_rad_s.x() : which == 1 ? e.lsq_rad_s.x() : e.ma_lsq_rad_s.x();
  }
  return w;
}

std::vector<double> weight_autocorr(const std::vector<double>& w) {
  std::vector<double> c(w.size(), 0.0);
  for (std::size_t k = 0; k < w.size(); ++k)
    for (std::size_t i = 0; i + k < w.size(); ++i) c[k] += w[i] * w[i + k];
  return c;
}

double variance(const std::vector<double>& c, const std::vector<double>& g) {
  double v = c[0] * g[0];
  for (std::size_t k = 1; k < c.size() && k < g.size(); ++k) v += 2.0 * c[k] * g[k];
  return v;
}

}  // namespace

int main() {
  std::vector<std::vector<double>> corr;
  std::vector<double> target;
  for (const auto& row : sim::kTable1) {
    const double t[3] = {row.mean_arcsec_s, row.lsq_arcsec_s, row.ma_lsq_arcsec_s};
    for (int f = 0; f < 3; ++f) {
      corr.push_back(weight_autocorr(filter_weights(row.window_ms, f)));
      target.push_back(t[f] * kRadPerArcsec);
    }
  }
  std::size_t max_len = 0;
  for (auto& c : corr) max_len = std::max(max_len, c.size());

  double best_err = 1e9;
  sim::GyroNoiseParams best;
  for (double d = 0.0; d <= 1.2; d += 0.01) {
    for (double tau : {0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0, 60.0}) {
      // Unit-variance basis for each component.
      sim::GyroNoiseParams pf{kRate, 0.0, d, 1.0, 700, 0.0, tau};
      sim::GyroNoiseParams pw{kRate, 1.0, d, 0.0, 700, 0.0, tau};
      sim::GyroNoiseParams pg{kRate, 0.0, d, 0.0, 700, 1.0, tau};
      const auto gf = sim::gyro_noise_autocovariance(pf, static_cast<int>(max_len));
      const auto gw = sim::gyro_noise_autocovariance(pw, static_cast<int>(max_len));
      const auto gg = sim::gyro_noise_autocovariance(pg, static_cast<int>(max_len));
      const std::size_t m = target.size();
      std::vector<std::array<double, 3>> a(m);
      for (std::size_t i = 0; i < m; ++i) {
        const double t2 = target[i] * target[i];
        a[i] = {variance(corr[i], gf) / t2, variance(corr[i], gw) / t2, variance(corr[i], gg) / t2};
      }
      // Minimise the largest relative std error over non-negative variances: coarse search over
      // the subsets via projected least squares, then report max error.
      for (int mask = 1; mask < 8; ++mask) {
        // Least squares of Σ (a·x − 1)² over components in mask.
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < m; ++i)
          for (int r = 0; r < 3; ++r) {
            if (!(mask >> r & 1)) continue;
            atb[r] += a[i][r];
            for (int c = 0; c < 3; ++c)
              if (mask >> c & 1) ata(r, c) += a[i][r] * a[i][c];
          }
        for (int r = 0; r < 3; ++r)
          if (!(mask >> r & 1)) ata(r, r) = 1.0;
        const Eigen::Vector3d x = ata.ldlt().solve(atb);
        if (x.minCoeff() < 0.0) continue;
        double err = 0.0;
        for (std::size_t i = 0; i < m; ++i) {
          const double v = a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2];
          err = std::max(err, std::fabs(std::sqrt(v) - 1.0));
        }
        if (err < best_err) {
          best_err = err;
          best = {kRate, std::sqrt(x[1]), d, std::sqrt(x[0]), 700, std::sqrt(x[2]), tau};
        }
      }
    }
  }
  std::printf("best: d=%.2f fd_sigma=%.3f\"/s white=%.3f\"/s gm_sigma=%.3f\"/s gm_tau=%.0fs  max rel err %.1f%%\n",
              best.fd_d, best.fd_sigma_rad_s * kArcsecPerRad, best.white_sigma_rad_s * kArcsecPerRad,
              best.gm_sigma_rad_s * kArcsecPerRad, best.gm_tau_s, 100.0 * best_err);
  const auto g = sim::gyro_noise_autocovariance(best, static_cast<int>(max_len));
  std::printf("%8s %22s %22s %22s\n", "T_ms", "mean paper/model", "lsq paper/model", "ma+lsq paper/model");
  for (std::size_t r = 0; r < sim::kTable1.size(); ++r) {
    std::printf("%8d", sim::kTable1[r].window_ms);
    for (int f = 0; f < 3; ++f) {
      const std::size_t i = r * 3 + f;
      std::printf("   %8.2f / %8.2f", target[i] * kArcsecPerRad, std::sqrt(variance(corr[i], g)) * kArcsecPerRad);
    }
    std::printf("\n");
  }
  return 0;
}
