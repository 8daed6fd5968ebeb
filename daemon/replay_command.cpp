#include "daemon/replay_command.hpp"

#include <cstdio>

#include "config/orientd_config.hpp"
#include "daemon/counters_text.hpp"
#include "io/csv.hpp"
#include "pipeline/replay.hpp"

namespace orientd {

int run_replay_command(const ReplayOptions& o) {
  const auto cfg = load_config_file(o.config_path);
  if (!cfg.ok()) {
    for (const auto& e : cfg.errors) std::fprintf(stderr, "%s\n", e.format().c_str());
    return 1;
  }
  const auto gyro = io::read_gyro_csv(o.gyro_path);
  if (!gyro.ok()) return std::fprintf(stderr, "orientd replay: %s\n", gyro.error.c_str()), 1;
  const auto trackers = io::read_trackers_csv(o.trackers_path);
  if (!trackers.ok()) return std::fprintf(stderr, "orientd replay: %s\n", trackers.error.c_str()), 1;
  auto est = make_estimator(cfg.config.estimator);
  if (!est) return std::fprintf(stderr, "orientd replay: unknown estimator kind\n"), 1;
  std::FILE* f = std::fopen(o.output_path.c_str(), "w");
  if (!f) return std::fprintf(stderr, "orientd replay: cannot write %s\n", o.output_path.c_str()), 1;
  io::write_output_header(f);
  replay(*est, gyro.value, trackers.value, feed_rule(cfg.config),
         [&](const EstimatorOutput& out) { io::write_output_row(f, out); });
  if (std::fclose(f) != 0) return std::fprintf(stderr, "orientd replay: write error on %s\n", o.output_path.c_str()), 1;
  const auto& c = est->counters();
  std::printf("orientd replay: %llu outputs (predict %llu, gyro %llu, single %llu, none %llu) -> %s\n",
              static_cast<unsigned long long>(c.outputs), static_cast<unsigned long long>(c.outputs_predict),
              static_cast<unsigned long long>(c.outputs_gyro), static_cast<unsigned long long>(c.outputs_single),
              static_cast<unsigned long long>(c.outputs_none), o.output_path.c_str());
  if (o.print_counters) std::fputs(format_counters(c).c_str(), stdout);
  return 0;
}

}  // namespace orientd
