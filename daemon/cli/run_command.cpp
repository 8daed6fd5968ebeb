#include "daemon/cli/run_command.hpp"

#include <cstdint>
#include "daemon/cli/subcommands.hpp"
#include <cstdio>
#include <utility>
#include <vector>

#include "daemon/services/counters_text.hpp"

namespace orientd {

bool load_run_config(const std::string& path, const std::vector<std::string>& overrides, double duration_s,
                     OrientdConfig& out) {
  ConfigResult r = path.empty() ? load_config_text(embedded_default_config(), "<built-in default.toml>", overrides)
                                : load_config_file(path, overrides);
  if (!r.ok()) {
    for (const auto& e : r.errors) std::fprintf(stderr, "%s\n", e.format().c_str());
    return false;
  }
  if (duration_s >= 0) {
    if (r.config.io.gyro == GyroSourceKind::kSim && (duration_s < 1.0 || duration_s > 7200.0)) {
      std::fprintf(stderr, "orientd: --duration: the built-in simulator pre-computes its run: give 1..7200 s\n");
      return false;
    }
    if (duration_s > 86400.0) {
      std::fprintf(stderr, "orientd: --duration: at most 86400 s (0: until SIGTERM)\n");
      return false;
    }
    r.config.run.duration = Duration::from_seconds(duration_s);
  }
  out = r.config;
  return true;
}

namespace {

// --counters nonzero: the runtime's and the estimator's counters that are not zero, three to a
// line, so that a run's summary fits on a screen; a zero counter is a loss that did not happen.
void print_nonzero_counters(const RunResult& r) {
  std::vector<std::pair<std::string, std::uint64_t>> nonzero;
#define ORIENTD_RC_TAKE(name) \
  if (r.counters.name != 0) nonzero.emplace_back(#name, r.counters.name);
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_TAKE)
#undef ORIENTD_RC_TAKE
#define ORIENTD_EST_TAKE(name) \
  if (r.estimator.counters.name != 0) nonzero.emplace_back(#name, r.estimator.counters.name);
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_EST_TAKE)
#undef ORIENTD_EST_TAKE
  std::size_t total = 0;
#define ORIENTD_COUNT_ONE(name) ++total;
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_COUNT_ONE)
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_COUNT_ONE)
#undef ORIENTD_COUNT_ONE
  std::printf("# counters: %zu of %zu nonzero (all of them: --counters all)\n", nonzero.size(), total);
  for (std::size_t i = 0; i < nonzero.size(); ++i)
    std::printf("%s%-22s %9llu%s", i % 3 == 0 ? "#   " : "  ", nonzero[i].first.c_str(),
                static_cast<unsigned long long>(nonzero[i].second), i % 3 == 2 || i + 1 == nonzero.size() ? "\n" : "");
}

}  // namespace

int run_run_command(const RunOptions& o) {
  // SIGTERM/SIGINT/SIGHUP are blocked from here on and read by the runtime from a signalfd, so a
  // stop that arrives while the config loads is seen at the first check, never lost or fatal.
  if (!block_stop_signals()) return std::fprintf(stderr, "orientd: cannot block SIGTERM/SIGINT\n"), 1;
  RuntimeOptions ro;
  if (!load_run_config(o.config_path, o.overrides, o.duration_s, ro.config)) return 1;
  ro.config_path = o.config_path;
  ro.config_overrides = o.overrides;
  ro.require_rt = o.require_rt;
  ro.record_dir = o.record_dir;
  ro.output_csv = o.output_csv;
  ro.print_frames = !o.no_frames;
  ro.print_status = !o.quiet;
  Runtime rt(std::move(ro));
  const RunResult r = rt.run();
  if (r.exit_code != 0 || !r.started) return r.exit_code;
  if (o.all_counters) {
    std::printf("# counters:\n");
#define ORIENTD_RC_PRINT(name) std::printf("#   %-26s %llu\n", #name, static_cast<unsigned long long>(r.counters.name));
    ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_PRINT)
#undef ORIENTD_RC_PRINT
    // The estimator's own (rejections, condition (4)/(6) cuts, output sources), in the same
    // form, so a script reading one counter reads any.
    const std::string est = format_counters(r.estimator.counters);
    std::size_t b = 0;
    while (b < est.size()) {
      const std::size_t e = est.find('\n', b);
      std::printf("# %s\n", est.substr(b, e - b).c_str());
      b = e == std::string::npos ? est.size() : e + 1;
    }
  } else {
    print_nonzero_counters(r);
  }
  std::printf("#   worst cycle (us)           acquisition %.1f, trackers %.1f, output %.1f (output includes its spin)\n",
              r.worst_cycle_us_acquisition, r.worst_cycle_us_trackers, r.worst_cycle_us_output);
  if (r.truth_compared > 0)
    std::printf("# error against the simulated truth over %llu outputs: attitude RMS %.2f %.2f %.2f arcsec, rate RMS %.2f arcsec/s\n",
                static_cast<unsigned long long>(r.truth_compared), r.att_rms_arcsec.x(), r.att_rms_arcsec.y(),
                r.att_rms_arcsec.z(), r.rate_rms_arcsec_s);
  std::fputs(r.phase_table.c_str(), stdout);
  return 0;
}

Subcommand add_run_subcommand(CLI::App& parent) {
  auto* run = parent.add_subcommand("run", "run the live daemon");
  auto o = std::make_shared<RunOptions>();
  auto counters_mode = std::make_shared<std::string>("all");
  run->add_option("--config", o->config_path, "config TOML (default: the built-in default, simulated sensors)");
  run->add_option("--duration", o->duration_s, "seconds to run (overrides run.duration_s; 0: until SIGTERM)")->check(seconds_check());
  run->add_flag("--require-rt", o->require_rt, "refuse to start without real-time scheduling and memory locking");
  run->add_option("--record", o->record_dir, "record inputs, truth, outputs and the effective config in this directory");
  run->add_option("--out", o->output_csv, "write output.csv here");
  run->add_option("--set", o->overrides, "KEY=VALUE: set one config key on top of the config (repeatable), e.g. --set sim.slew_start_s=60")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("--no-frames", o->no_frames, "do not print the output frames");
  run->add_flag("--quiet", o->quiet, "no periodic status lines");
  run->add_option("--counters", *counters_mode, "counters printed at the end: all, or only the nonzero ones")
      ->check(CLI::IsMember({"all", "nonzero"}))->capture_default_str();
  return {run, [o, counters_mode] {
            o->all_counters = *counters_mode == "all";
            return run_run_command(*o);
          }};
}

}  // namespace orientd
