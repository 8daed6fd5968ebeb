// Evaluation of an output series against the simulator's truth: attitude error per axis and
// total, rate error, RMS / 95 % / max, per phase; missing, duplicate and off-grid outputs.
#pragma once

#include <string>
#include <vector>

#include "io/csv.hpp"
#include "sim/scenario.hpp"

namespace orientd::sim {

struct AxisStats {
  double rms[4] = {0, 0, 0, 0};   // x, y, z, total (norm)
  double p95[4] = {0, 0, 0, 0};
  double max[4] = {0, 0, 0, 0};
};

struct PhaseResult {
  std::string name;
  std::size_t count = 0;
  AxisStats attitude_arcsec;
  AxisStats rate_arcsec_s;
  std::size_t source_counts[4] = {0, 0, 0, 0};  // none, predict, gyro, single
  double mean_window = 0;
  bool all_finite = true;
};

struct EvalResult {
  std::vector<PhaseResult> phases;  // "all" first
  std::size_t outputs = 0, missing = 0, duplicate = 0, off_grid = 0, non_finite = 0;
  // Matched outputs with source "none" (start-up before any estimate: an identity quaternion
  // flagged as no solution): counted here, left out of every statistic and of the series.
  std::size_t no_source = 0;
  // Truth rows within the outputs' span [first, last output] (what a run of that span should give)
  // and the outputs matched to one of them by time tag.
  std::size_t expected = 0, matched = 0;
  // At least 99 % of the expected outputs matched (and at least one): the evaluation measured the
  // run, not an empty intersection (e.g. outputs on another phase of the grid than the truth).
  bool covers() const { return expected > 0 && static_cast<double>(matched) >= 0.99 * static_cast<double>(expected); }
  // Per output, for plots: time, |ω_truth| °/s, window, total attitude error ″, total rate error ″/s.
  struct Point { double t_s, rate_deg_s; int window; double att_err_arcsec, rate_err_arcsec_s; int source; };
  std::vector<Point> series;
};

// Outputs before `skip_until`, and outputs without a source, are excluded from the statistics,
// not from the counts.
EvalResult evaluate(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                    const std::vector<Phase>& phases, Timestamp skip_until);

std::string format_report(const EvalResult& r);

// The named phase ("all" is the whole run); an empty result (count 0) when there is none.
const PhaseResult& find_phase(const EvalResult& r, const std::string& name);

// phases.csv: name,start_s,end_s
io::Parsed<std::vector<Phase>> read_phases_csv(const std::string& path);
void write_phases_csv(const std::string& path, const std::vector<Phase>& phases);

// Writes a PNG like the paper's Figs. 6–8 (rate profile, window M, attitude error) with gnuplot;
// returns an error text, empty on success.
std::string plot_series(const EvalResult& r, const std::string& png_path, const std::string& title);

}  // namespace orientd::sim
