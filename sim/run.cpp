#include "sim/run.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "pipeline/replay.hpp"

namespace orientd::sim {

ScenarioRun run_scenario(const ScenarioSpec& spec, double skip_s,
                         const std::function<void(const EstimatorOutput&, const Estimator&)>& on_output) {
  ScenarioRun r;
  r.data = generate(spec);
  auto est = make_estimator(r.data.config);
  if (spec.restored && !restore_state(*est, *spec.restored))
    throw std::invalid_argument("run_scenario: the estimator refused the restored state");
  replay(*est, r.data.gyro, r.data.trackers, r.data.feed, [&](const EstimatorOutput& o) {
    r.outputs.push_back(o);
    if (on_output) on_output(o, *est);
  });
  r.counters = est->counters();
  r.calibration_end = est->calibration();
  r.lambda_end = est->lambda();
  r.eval = evaluate(r.data.truth, r.outputs, r.data.phases, Timestamp{} + Duration::from_seconds(skip_s));
  return r;
}

std::string output_csv(const std::vector<EstimatorOutput>& outputs) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  if (!f) return {};
  io::write_output_header(f);
  for (const auto& o : outputs) io::write_output_row(f, o);
  std::fclose(f);
  std::string s(buf, len);
  std::free(buf);
  return s;
}

}  // namespace orientd::sim
