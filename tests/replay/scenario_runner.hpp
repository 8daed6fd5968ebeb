// Runs a simulated scenario through the estimator in memory and evaluates it.
#pragma once

#include <string>

#include "io/csv.hpp"
#include "pipeline/estimator.hpp"
#include "pipeline/replay.hpp"
#include "sim/evaluate.hpp"
#include "sim/scenario.hpp"

namespace orientd::testing {

struct RunResult {
  sim::EvalResult eval;
  EstimatorCounters counters;
  std::string csv;  // output.csv text
};

inline RunResult run_scenario(const sim::ScenarioSpec& spec, double skip_s = 60.0, bool want_csv = false) {
  const auto d = sim::generate(spec);
  auto est = make_estimator(d.config);
  std::vector<EstimatorOutput> outs;
  replay(*est, d.gyro, d.trackers, Duration::from_ms(100), [&](const EstimatorOutput& o) { outs.push_back(o); });
  std::vector<io::TruthSample> truth;
  for (const auto& t : d.truth) truth.push_back({t.t, t.q_inertial_from_body, t.omega_body_rad_s});
  RunResult r;
  r.eval = sim::evaluate(truth, outs, d.phases, Timestamp{} + Duration::from_seconds(skip_s));
  r.counters = est->counters();
  if (want_csv) {
    char* buf = nullptr;
    std::size_t len = 0;
    std::FILE* f = open_memstream(&buf, &len);
    io::write_output_header(f);
    for (const auto& o : outs) io::write_output_row(f, o);
    std::fclose(f);
    r.csv.assign(buf, len);
    std::free(buf);
  }
  return r;
}

inline const sim::PhaseResult& phase(const RunResult& r, const std::string& name) {
  for (const auto& p : r.eval.phases)
    if (p.name == name) return p;
  static sim::PhaseResult none;
  return none;
}

}  // namespace orientd::testing
