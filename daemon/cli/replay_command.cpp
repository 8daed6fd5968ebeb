#include "daemon/cli/replay_command.hpp"

#include <sys/resource.h>
#include "daemon/cli/subcommands.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "config/orientd_config.hpp"
#include "daemon/services/counters_text.hpp"
#include "io/csv.hpp"
#include "io/csv_stream.hpp"
#include "pipeline/replay.hpp"

namespace orientd {
namespace {
// A gyro row further than this after the previous one is refused as a stamp in the future: the
// replay would otherwise produce outputs across the jump (a rate-sensor gap, however long, in a
// real recording is far shorter).
constexpr Duration kMaxGyroJump = Duration::from_s(600);
}  // namespace

int run_replay_command(const ReplayOptions& o) {
  const auto cfg = load_config_file(o.config_path);
  if (!cfg.ok()) {
    for (const auto& e : cfg.errors) std::fprintf(stderr, "%s\n", e.format().c_str());
    return 1;
  }
  // Streamed: one row of each file in memory at a time (io/csv_stream.hpp).
  io::GyroCsvStream gyro(o.gyro_path, kMaxGyroJump);
  io::TrackerCsvStream trackers(o.trackers_path);
  auto est = make_estimator(cfg.config.estimator);
  if (!est) return std::fprintf(stderr, "orientd replay: unknown estimator kind\n"), 1;
  std::FILE* f = std::fopen(o.output_path.c_str(), "w");
  if (!f) return std::fprintf(stderr, "orientd replay: cannot write %s: %s\n", o.output_path.c_str(), std::strerror(errno)), 1;
  io::write_output_header(f);
  const ReplayResult run = replay_sources(*est, gyro, trackers, feed_rule(cfg.config),
                                          [&](const EstimatorOutput& out) { io::write_output_row(f, out); });
  if (std::fclose(f) != 0) return std::fprintf(stderr, "orientd replay: write error on %s\n", o.output_path.c_str()), 1;
  // A bad row stops the run at that row: the output so far is written, the command fails.
  for (const std::string* e : {&gyro.error(), &trackers.error()})
    if (!e->empty()) return std::fprintf(stderr, "orientd replay: %s (output up to there in %s)\n", e->c_str(), o.output_path.c_str()), 1;
  if (run.trackers_after_end > 0)
    std::printf("orientd replay: %llu tracker rows arrived after the last gyro sample's cycle: not used\n",
                static_cast<unsigned long long>(run.trackers_after_end));
  const auto& c = est->counters();
  std::printf("orientd replay: %llu outputs (predict %llu, gyro %llu, single %llu, none %llu) -> %s\n",
              static_cast<unsigned long long>(c.outputs), static_cast<unsigned long long>(c.outputs_predict),
              static_cast<unsigned long long>(c.outputs_gyro), static_cast<unsigned long long>(c.outputs_single),
              static_cast<unsigned long long>(c.outputs_none), o.output_path.c_str());
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) == 0) std::printf("orientd replay: max RSS %ld KiB\n", ru.ru_maxrss);
  if (o.print_counters) std::fputs(format_counters(c).c_str(), stdout);
  return 0;
}

Subcommand add_replay_subcommand(CLI::App& parent) {
  auto* replay = parent.add_subcommand("replay", "run the estimator over recorded inputs on a virtual clock");
  auto o = std::make_shared<ReplayOptions>();
  replay->add_option("--config", o->config_path, "config TOML (the daemon's own format)")->required();
  replay->add_option("--gyro", o->gyro_path, "gyro.csv")->required();
  replay->add_option("--trackers", o->trackers_path, "trackers.csv")->required();
  replay->add_option("--out", o->output_path, "output.csv to write")->required();
  replay->add_flag("--counters", o->print_counters, "print every counter at the end");
  return {replay, [o] { return run_replay_command(*o); }};
}

}  // namespace orientd
