// The paper's Table 1: RMS of the rate (″/s) at constant rate, per averaging time and filter.
#pragma once

#include <array>

namespace orientd::bench {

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

}  // namespace orientd::bench
