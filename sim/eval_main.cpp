// orientd-eval: an output.csv against the simulator's truth.csv.
//   orientd-eval --truth DIR/truth.csv --output out.csv [--phases DIR/phases.csv] [--plot fig.png]
#include <CLI/CLI.hpp>
#include <cstdio>

#include "io/csv.hpp"
#include "sim/consistency.hpp"
#include "sim/evaluate.hpp"

using namespace orientd;

int main(int argc, char** argv) {
  CLI::App app{"orientd-eval: attitude and rate errors against truth"};
  app.set_version_flag("--version", "orientd-eval " ORIENTD_VERSION);
  std::string truth_path, output_path, phases_path, plot_path;
  double skip_s = 10.0;
  app.add_option("--truth", truth_path, "truth.csv")->required();
  app.add_option("--output", output_path, "output.csv")->required();
  app.add_option("--phases", phases_path, "phases.csv (name,start_s,end_s)");
  app.add_option("--plot", plot_path, "write a PNG: rate profile, window M, errors");
  app.add_option("--skip", skip_s, "exclude the first seconds from the statistics (start-up), counted from the first truth row: "
                 "a live recording's times are on the monotonic clock, not from 0");
  CLI11_PARSE(app, argc, argv);
  const auto truth = io::read_truth_csv(truth_path);
  if (!truth.ok()) return std::fprintf(stderr, "orientd-eval: %s\n", truth.status.message().c_str()), 1;
  const auto out = io::read_output_csv(output_path);
  if (!out.ok()) return std::fprintf(stderr, "orientd-eval: %s\n", out.status.message().c_str()), 1;
  std::vector<sim::Phase> phases;
  if (!phases_path.empty()) {
    auto p = sim::read_phases_csv(phases_path);
    if (!p.ok()) return std::fprintf(stderr, "orientd-eval: %s\n", p.status.message().c_str()), 1;
    phases = p.value;
  }
  const Timestamp first = truth.value.empty() ? Timestamp{} : truth.value.front().t;
  const auto r = sim::evaluate(truth.value, out.value, phases, first + Duration::from_seconds(skip_s));
  std::fputs(sim::format_report(r).c_str(), stdout);
  // The estimator's own 1σ against its errors, where output.csv states one (orientd writes it).
  for (const auto& p : r.phases) {
    const auto c = sim::consistency(truth.value, out.value, phases, p.name, first + Duration::from_seconds(skip_s));
    if (c.count > 0)
      std::printf("nees  %-8s attitude %.2f rate %.2f (mean over %zu outputs with a stated 1 sigma; 3 when it is right)\n",
                  p.name.c_str(), c.attitude_nees, c.rate_nees, c.count);
  }
  if (!plot_path.empty()) {
    const auto err = sim::plot_series(r, plot_path, output_path);
    if (!err.empty()) std::fprintf(stderr, "orientd-eval: %s\n", err.c_str());
    else std::printf("plot: %s\n", plot_path.c_str());
  }
  if (!r.covers()) {
    std::fprintf(stderr,
                 "orientd-eval: matched %zu of %zu expected outputs (truth rows within the outputs' span; need 99 %%): "
                 "%s\n",
                 r.matched, r.expected,
                 r.outputs == 0 ? "the output file has no rows"
                 : r.off_grid >= r.outputs / 2
                     ? "most time tags are not on the truth's grid (output.phase_s of the replay config vs the "
                       "simulator's?)"
                     : "outputs are missing inside the span");
    return 4;
  }
  return r.non_finite ? 3 : 0;
}
