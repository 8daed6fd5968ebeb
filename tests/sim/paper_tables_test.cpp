// The paper's Tables 1 and 2 against this code, on the same fixed seeds and lengths as
// docs/results.md (bench/reproduce prints the same experiments).
#include "sim/paper_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace orientd;

TEST(PaperTables, Table1EveryRowOfEveryColumnWithin15Percent) {
  const auto r = sim::measure_table1(3000.0);
  for (std::size_t i = 0; i < sim::kTable1.size(); ++i) {
    const auto& p = sim::kTable1[i];
    EXPECT_NEAR(r.mean_arcsec_s[i] / p.mean_arcsec_s, 1.0, 0.15) << "mean, T = " << p.window_ms << " ms";
    EXPECT_NEAR(r.lsq_arcsec_s[i] / p.lsq_arcsec_s, 1.0, 0.15) << "LSQ, T = " << p.window_ms << " ms";
    EXPECT_NEAR(r.ma_lsq_arcsec_s[i] / p.ma_lsq_arcsec_s, 1.0, 0.15) << "MA + LSQ, T = " << p.window_ms << " ms";
  }
}

// The acceptance bound: the calibrated scale factor no worse than twice the paper's error, in
// every range, for the mean and for the worst of the 9 sensors; the offset error after 20
// estimates is reported (the paper claims < 1 ″/s).
TEST(PaperTables, Table2ScaleErrorWithinTwiceThePapers) {
  for (const auto& paper : sim::kTable2) {
    const auto r = sim::measure_table2(paper.top_deg_s, CalibrationConfig{});
    std::printf("0-%g deg/s: scale error mean %.3f %%, max %.3f %% (paper %.2f %%); offset error %.2f arcsec/s RMS "
                "over %d sensors\n",
                paper.top_deg_s, r.scale_error_mean_pct, r.scale_error_max_pct, paper.scale_error_pct,
                r.offset_error_rms_arcsec_s, r.offset_sensors);
    EXPECT_LE(r.scale_error_mean_pct, 2.0 * paper.scale_error_pct) << paper.top_deg_s;
    EXPECT_LE(r.scale_error_max_pct, 2.0 * paper.scale_error_pct) << paper.top_deg_s;
    EXPECT_EQ(r.offset_sensors, 9) << "every sensor has 20 offset estimates before the acceleration";
    EXPECT_TRUE(std::isfinite(r.offset_error_rms_arcsec_s));
    EXPECT_LT(r.offset_error_rms_arcsec_s, 2.0);
  }
}

// docs/results.md explains the gap to the paper with this run: one estimate, not averaged, is off
// by about the error of the 1 s mean it is made from (Table 1: 11.61 ″/s at 1000 ms), at the
// top of every range. If that stops holding, the explanation there is wrong.
TEST(PaperTables, Table2OneEstimateIsOffByTheOneSecondMeansError) {
  const CalibrationConfig single = sim::single_estimate_calibration();
  for (const auto& paper : sim::kTable2) {
    const auto r = sim::measure_table2(paper.top_deg_s, single);
    const double rate_error_arcsec_s = r.scale_error_mean_pct / 100.0 * paper.top_deg_s * 3600.0;
    EXPECT_NEAR(rate_error_arcsec_s / sim::kOneSecondMeanArcsecS, 1.0, 0.3) << paper.top_deg_s;
  }
}
