// The paper's Tables 1 and 2: its published values, and the experiments that reproduce them with
// this code (bench/reproduce writes them to docs/results.md; tests/sim/paper_tables_test holds
// them to the acceptance bounds). Both are deterministic: fixed seeds, no clocks.
#pragma once

#include <array>

#include "pipeline/estimator_config.hpp"

namespace orientd::sim {

// Table 1: RMS of the rate (″/s) at constant rate, per averaging time and filter.
struct Table1Row {
  int window_ms;
  double mean_arcsec_s;
  double lsq_arcsec_s;
  double ma_lsq_arcsec_s;
};

inline constexpr std::array<Table1Row, 10> kTable1 = {{
    {50, 130.72, 370.76, 128.17},
    {100, 70.66, 197.26, 77.67},
    {200, 39.29, 107.92, 55.70},
    {300, 28.57, 78.24, 38.50},
    {400, 22.6, 60.1, 30.72},
    {500, 18.5, 49.26, 25.46},
    {750, 14.16, 36.05, 21.80},
    {1000, 11.61, 28.62, 18.15},
    {2000, 7.74, 16.99, 12.52},
    {3000, 6.72, 12.55, 10.18},
}};

// Table 2: scale-factor error (%) after calibration over a rate range 0..top.
struct Table2Row {
  double top_deg_s;
  double scale_error_pct;
};
inline constexpr std::array<Table2Row, 3> kTable2 = {{{1.0, 0.58}, {2.0, 0.30}, {4.0, 0.18}}};

// Our Table 1: the three filters of pipeline/rate_filters on the default noise model (sim/gyro_noise)
// at zero rate, `seconds` of 700 Hz samples on each of three channels, RMS over every 0.5 s.
struct Table1Result {
  std::array<double, 10> mean_arcsec_s{}, lsq_arcsec_s{}, ma_lsq_arcsec_s{};  // rows of kTable1
};
Table1Result measure_table1(double seconds);

// Our Table 2: scenario `accel` (120 s at rest, then uniform acceleration about (1,1,1)/√3 until
// each sensor's rate reaches `top_deg_s`, over 120 s), ground scale factors 1 % (1σ) off, seeds
// 1..3, with the given calibration settings.
struct Table2Result {
  double scale_error_mean_pct = 0;  // |k_calibrated / k_true − 1| at the end, over 9 sensors
  double scale_error_max_pct = 0;
  double offset_error_rms_arcsec_s = 0;  // at the start of the acceleration, sensors with ≥ 20 estimates
  int offset_sensors = 0;
};
Table2Result measure_table2(double top_deg_s, const CalibrationConfig& calibration);

// The calibration with one estimate in use and no gate or step bound: its final error is that
// of the last single estimate (docs/results.md explains the gap to the paper with it).
inline CalibrationConfig single_estimate_calibration() {
  CalibrationConfig c{};
  c.average_count = 1;
  c.scale_outlier_rel = 1.0;
  c.scale_max_step_rel = 1.0;
  return c;
}
// Table 1's 1 s mean: the signal one scale estimate is made from.
inline constexpr double kOneSecondMeanArcsecS = kTable1[7].mean_arcsec_s;
static_assert(kTable1[7].window_ms == 1000);

}  // namespace orientd::sim
