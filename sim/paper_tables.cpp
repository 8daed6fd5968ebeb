#include "sim/paper_tables.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/rate_filters.hpp"
#include "sim/gyro_noise.hpp"
#include "sim/run.hpp"

namespace orientd::sim {

Table1Result measure_table1(double seconds) {
  const auto p = default_gyro_noise();
  std::array<GyroNoiseChannel, 3> ch = {GyroNoiseChannel(p, 101), GyroNoiseChannel(p, 102), GyroNoiseChannel(p, 103)};
  std::vector<RateFilterBank> banks;
  for (const auto& row : kTable1) {
    RateFilterConfig c;
    c.window = Duration::from_ms(row.window_ms);
    banks.emplace_back(c, 4096);
  }
  std::array<double, 10> s_mean{}, s_lsq{}, s_ma{};
  long n_eval = 0;
  const long n = static_cast<long>(seconds * 700);
  for (long k = 0; k < n; ++k) {
    const Timestamp t = Timestamp::from_ns(std::llround(static_cast<double>(k) * 1e9 / 700.0));
    const RateSample s{t, Vec3(ch[0].next(), ch[1].next(), ch[2].next())};
    for (auto& b : banks) b.push(s);
    if (k > 3 * 700 && k % 350 == 0) {  // every 0.5 s, after the longest window has filled
      ++n_eval;
      for (std::size_t i = 0; i < banks.size(); ++i) {
        const auto e = banks[i].evaluate(t);
        s_mean[i] += e.mean_rad_s.squaredNorm();
        s_lsq[i] += e.lsq_rad_s.squaredNorm();
        s_ma[i] += e.ma_lsq_rad_s.squaredNorm();
      }
    }
  }
  Table1Result r{};
  const double d = 3.0 * static_cast<double>(std::max(n_eval, 1L));
  for (std::size_t i = 0; i < kTable1.size(); ++i) {
    r.mean_arcsec_s[i] = std::sqrt(s_mean[i] / d) * kArcsecPerRad;
    r.lsq_arcsec_s[i] = std::sqrt(s_lsq[i] / d) * kArcsecPerRad;
    r.ma_lsq_arcsec_s[i] = std::sqrt(s_ma[i] / d) * kArcsecPerRad;
  }
  return r;
}

Table2Result measure_table2(double top_deg_s, const CalibrationConfig& calibration) {
  Table2Result row;
  double off2 = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ScenarioSpec s;
    s.base_config.kind = "joint";  // the paper's estimator
    s.motion = "accel";
    s.slew_start_s = 120;
    s.duration_s = 240;
    s.seed = seed;
    s.max_rate_deg_s = top_deg_s * std::sqrt(3.0);  // about (1,1,1)/√3: each sensor reaches top
    s.scale_error_rel = 0.01;
    s.bias_walk_arcsec_s_per_sqrt_s = 0.0;
    s.base_config.calibration = calibration;
    CalibrationState at_accel_start{};
    bool captured = false;
    const Timestamp accel_start = Timestamp{} + Duration::from_seconds(s.slew_start_s);
    const auto r = run_scenario(s, 0, [&](const EstimatorOutput& o, const Estimator& est) {
      if (!captured && o.t >= accel_start) {
        at_accel_start = est.calibration();
        captured = true;
      }
    });
    for (int i = 0; i < 3; ++i) {
      const double e = std::fabs(r.calibration_end.params.scale_per_rad_s[i] / r.data.true_scale_per_rad_s[i] - 1.0) * 100.0;
      row.scale_error_mean_pct += e;
      row.scale_error_max_pct = std::max(row.scale_error_max_pct, e);
      ++n;
      if (at_accel_start.offset_updates[i] >= 20) {
        const double eo =
            (at_accel_start.params.offset[i] - r.data.true_offset_end[i]) / r.data.true_scale_per_rad_s[i] * kArcsecPerRad;
        off2 += eo * eo;
        ++row.offset_sensors;
      }
    }
  }
  row.scale_error_mean_pct /= n;
  row.offset_error_rms_arcsec_s = row.offset_sensors ? std::sqrt(off2 / row.offset_sensors) : 0.0;
  return row;
}

}  // namespace orientd::sim
