#include "daemon/cli/latency_command.hpp"

#include <fcntl.h>
#include "daemon/cli/subcommands.hpp"
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace orientd {
namespace {

struct Named {
  const char* name;
  const char* what;
  const char* from_to;  // the plot's legend: from where to where
  const LatencyHistogram* h;
};

std::string summary_json(const LatencySummary& s) {
  char b[256];
  std::snprintf(b, sizeof b,
                "{\"count\": %llu, \"min_us\": %.3f, \"median_us\": %.3f, \"p99_us\": %.3f, \"p99_9_us\": %.3f, "
                "\"max_us\": %.3f, \"overflow\": %llu}",
                static_cast<unsigned long long>(s.count), s.min_us, s.median_us, s.p99_us, s.p999_us, s.max_us,
                static_cast<unsigned long long>(s.overflow));
  return b;
}

void print_row(const char* name, const LatencySummary& s) {
  std::printf("%-22s %9llu %9.1f %9.1f %9.1f %9.1f %9.1f\n", name, static_cast<unsigned long long>(s.count), s.min_us,
              s.median_us, s.p99_us, s.p999_us, s.max_us);
}

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

double send_deadline_us(const OrientdConfig& cfg) { return cfg.run.send_deadline.to_seconds() * 1e6; }

// Starts cyclictest with its output in `out_path`; returns its pid or -1.
pid_t start_cyclictest(const ThreadConfig& t, double rate_hz, double duration_s, const std::string& out_path) {
  const std::string interval = std::to_string(static_cast<long>(1e6 / rate_hz + 0.5));
  const std::string dur = std::to_string(static_cast<long>(duration_s + 0.5));
  const std::string prio = std::to_string(t.priority > 0 ? t.priority : 80);
  std::vector<std::string> args = {"cyclictest", "-q", "-m", "-t", "1", "-p", prio, "--policy=fifo",
                                   "-i", interval, "-D", dur, "-h", "20000"};
  if (t.cpu >= 0) args.insert(args.end(), {"-a", std::to_string(t.cpu)});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "cyclictest", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

using Bins = std::vector<std::pair<double, std::uint64_t>>;

// A cyclictest run beside one of the daemon's threads: its CPU, priority and period.
struct CyclicRun {
  // The title goes into a single-quoted gnuplot string: no apostrophes.
  CyclicRun(const char* n, const char* t, std::string path) : name(n), title(t), out_path(std::move(path)) {}
  const char* name;   // its histogram's name in the report and the plot
  const char* title;  // the plot's legend
  std::string out_path;
  pid_t pid = -1;
  bool parsed = false;
  LatencySummary summary{};
  Bins bins;
};

void write_plot(const std::string& png, const std::vector<Named>& hs, const std::vector<const CyclicRun*>& cyclic) {
  const std::string dat = png + ".dat";
  std::ofstream d(dat);
  int blocks = 0;
  std::vector<std::string> titles;
  for (const auto& n : hs) {
    if (std::string(n.name) == "ring_transit") continue;  // 10 µs bins up to 100 ms: its own scale
    d << "# " << n.name << "\n";
    for (const auto& [edge, count] : n.h->nonempty_bins()) d << edge << " " << count << "\n";
    d << "\n\n";
    titles.push_back(std::string(n.name) + ": " + n.from_to);
    ++blocks;
  }
  for (const CyclicRun* c : cyclic) {
    if (!c->parsed) continue;
    d << "# " << c->name << "\n";
    for (const auto& [edge, count] : c->bins) d << edge << " " << count << "\n";
    d << "\n\n";
    titles.push_back(std::string(c->name) + ": " + c->title);
    ++blocks;
  }
  d.close();
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,650 noenhanced\nset output '" << png << "'\n"
    << "set logscale y\nset logscale x\nset xlabel 'latency (us, 1 us bins), each from -> to on CLOCK_MONOTONIC'\nset ylabel 'count'\n"
    << "set title 'orientd latency histograms (ring_transit, up to one 100 ms period by design, is in the report only)'\nset key outside right\nplot ";
  for (int i = 0; i < blocks; ++i)
    g << (i ? ", " : "") << "'" << dat << "' index " << i << " using ($1 > 0 ? $1 : 0.5):2 with steps title '"
      << titles[static_cast<std::size_t>(i)] << "'";
  g << "\n";
  if (std::FILE* p = popen("gnuplot 2>/dev/null", "w")) {
    std::fputs(g.str().c_str(), p);
    if (pclose(p) != 0) std::fprintf(stderr, "orientd latency: gnuplot failed; histogram data in %s\n", dat.c_str());
  }
}

}  // namespace

bool parse_cyclictest_histogram(const std::string& text, LatencySummary& out,
                                std::vector<std::pair<double, std::uint64_t>>& bins) {
  std::istringstream in(text);
  std::string line;
  double min_us = -1, max_us = -1;
  std::uint64_t overflow = 0;
  while (std::getline(in, line)) {
    unsigned long us = 0, count = 0;
    if (line.rfind("# Min Latencies:", 0) == 0) min_us = std::atof(line.c_str() + 16);
    else if (line.rfind("# Max Latencies:", 0) == 0) max_us = std::atof(line.c_str() + 16);
    else if (line.rfind("# Histogram Overflows:", 0) == 0) overflow = std::strtoull(line.c_str() + 22, nullptr, 10);
    else if (line[0] != '#' && std::sscanf(line.c_str(), "%lu %lu", &us, &count) == 2 && count > 0)
      bins.emplace_back(static_cast<double>(us + 1), count);  // bin "us" holds [us, us+1)
  }
  if (bins.empty() || max_us < 0) return false;
  if (overflow > 0) bins.emplace_back(max_us, overflow);
  out = summarize_bins(bins, min_us, max_us);
  out.overflow = overflow;
  return true;
}

std::uint64_t count_at_least(const std::vector<std::pair<double, std::uint64_t>>& bins, double threshold_us) {
  std::uint64_t n = 0;
  for (const auto& [edge, count] : bins)
    if (edge - 1.0 >= threshold_us) n += count;  // the bin's lower edge; the overflow bin sits at the max
  return n;
}

namespace {

// The JSON report: every histogram's summary, cyclictest's beside trigger_wake, the counters, the
// worst loop bodies and the live error against the simulated truth.
void write_report_json(const std::string& path, const RunResult& r, const std::vector<Named>& hs,
                       const CyclicRun& at_acquisition, const CyclicRun& at_output, double deadline_us) {
  const bool have_cyc = at_acquisition.parsed;
  const LatencySummary cyc = at_acquisition.summary;
  const LatencySummary wake = hs.front().h->summary();  // trigger_wake
  std::ofstream j(path);
  j << "{\n  \"duration_s\": " << r.run_s << ",\n  \"stop_reason\": \"" << r.stop_reason << "\",\n  \"healthy\": "
    << (r.healthy ? "true" : "false") << ",\n  \"histograms_us\": {\n";
  for (std::size_t i = 0; i < hs.size(); ++i)
    j << "    \"" << hs[i].name << "\": " << summary_json(hs[i].h->summary()) << (i + 1 < hs.size() ? ",\n" : "\n");
  j << "  },\n  \"cyclictest_us\": " << (have_cyc ? summary_json(cyc) : "null") << ",\n";
  if (have_cyc) {
    j << "  \"trigger_wake_over_cyclictest\": {\"median\": " << ratio(wake.median_us, cyc.median_us)
      << ", \"p99\": " << ratio(wake.p99_us, cyc.p99_us) << ", \"p99_9\": " << ratio(wake.p999_us, cyc.p999_us)
      << ", \"max\": " << ratio(wake.max_us, cyc.max_us) << "},\n";
  }
  // Beside the output thread: how often any thread of its CPU and priority is kept off the CPU
  // past the send deadline, against how often the output thread's send missed it.
  if (at_output.parsed) {
    j << "  \"cyclictest_output_us\": " << summary_json(at_output.summary) << ",\n"
      << "  \"send_late_vs_cyclictest_output\": {\"deadline_us\": " << deadline_us << ", \"sends\": "
      << r.counters.output_cycles << ", \"sends_late\": " << r.counters.deadline_misses << ", \"wakeups\": "
      << at_output.summary.count << ", \"wakeups_late\": " << count_at_least(at_output.bins, deadline_us) << "},\n";
  }
  j << "  \"counters\": {";
  bool first = true;
#define ORIENTD_RC_JSON(name) j << (first ? "" : ", ") << "\"" #name "\": " << r.counters.name, first = false;
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_RC_JSON)
#undef ORIENTD_RC_JSON
  j << "},\n  \"worst_cycle_us\": {\"acquisition\": " << r.worst_cycle_us_acquisition << ", \"trackers\": "
    << r.worst_cycle_us_trackers << ", \"output\": " << r.worst_cycle_us_output << "}";
  j << ",\n  \"truth_rms\": {\"outputs\": " << r.truth_compared << ", \"attitude_arcsec\": [" << r.att_rms_arcsec.x() << ", "
    << r.att_rms_arcsec.y() << ", " << r.att_rms_arcsec.z() << "], \"rate_arcsec_s\": " << r.rate_rms_arcsec_s << "}\n}\n";
  j.close();
}

}  // namespace

int run_latency_command(LatencyOptions o) {
  if (o.run.duration_s < 0) o.run.duration_s = 60;
  RuntimeOptions ro;
  if (!load_run_config(o.run.config_path, o.run.overrides, o.run.duration_s, ro.config)) return 1;
  ro.require_rt = o.run.require_rt;
  ro.print_frames = false;
  ro.print_status = true;
  const OrientdConfig cfg = ro.config;

  CyclicRun at_acq{"cyclictest", "timer -> awake, beside acquisition", o.report_json + ".cyclictest.txt"};
  CyclicRun at_out{"cyclictest_output", "timer -> awake, beside output",
                   o.report_json + ".cyclictest-output.txt"};
  const double duration_s = cfg.run.duration.to_seconds();
  if (o.cyclictest) at_acq.pid = start_cyclictest(cfg.threads.acquisition, cfg.estimator.gyro.nominal_rate_hz, duration_s, at_acq.out_path);
  if (o.cyclictest_output) at_out.pid = start_cyclictest(cfg.threads.output, cfg.output.rate_hz, duration_s, at_out.out_path);
  if ((o.cyclictest && at_acq.pid < 0) || (o.cyclictest_output && at_out.pid < 0))
    std::fprintf(stderr, "orientd latency: cannot start cyclictest (install rt-tests)\n");
  Runtime rt(std::move(ro));
  const RunResult r = rt.run();
  for (CyclicRun* c : {&at_acq, &at_out}) {
    if (c->pid <= 0) continue;
    int status = 0;
    waitpid(c->pid, &status, 0);
    std::ifstream in(c->out_path);
    std::stringstream ss;
    ss << in.rdbuf();
    c->parsed = parse_cyclictest_histogram(ss.str(), c->summary, c->bins);
    if (!c->parsed) std::fprintf(stderr, "orientd latency: could not read cyclictest's histogram (%s)\n", c->out_path.c_str());
  }
  const bool have_cyc = at_acq.parsed;
  const LatencySummary& cyc = at_acq.summary;
  if (r.exit_code != 0 || !r.started) return r.exit_code;  // no run, no report

  const RuntimeHistograms& h = rt.histograms();
  const std::vector<Named> hs = {
      {"trigger_wake", "acquisition thread's wake-up minus the trigger edge's time (what cyclictest measures)", "edge -> acquisition awake", &h.trigger_wake},
      {"acquisition_exec", "acquisition: from its wake-up to the sample pushed into the gyro ring", "acquisition awake -> sample pushed", &h.acquisition_exec},
      {"ring_transit", "a gyro sample from its push to the output thread taking it; the output thread drains the ring "
                       "once per 100 ms cycle, so up to one period by design (median about half); not plotted", "sample pushed -> taken", &h.ring_transit},
      {"output_wake", "output thread's wake-up minus its deadline t_j - run.compute_lead_s", "t_j - lead -> output awake", &h.output_wake},
      {"feed", "output: feeding the cycle's inputs to the estimator (filters, calibration, fusion)", "feeding the inputs", &h.feed},
      {"predict", "output: the estimate for t_j (predictor or integration)", "estimate for t_j", &h.predict},
      {"cycle_compute", "output: feed + estimate, the estimator's work per cycle (wake-up excluded; includes the "
                        "per-sample timing below)", "feed + estimate", &h.cycle_compute},
      {"gyro_sample", "output: one rate-sensor sample into the estimator (each sample timed on its own)", "one sample fed", &h.gyro_sample},
      {"encode", "output: encoding the CAN frames of the set", "CAN encoding", &h.encode},
      {"send_minus_tj", "the moment the set was sent minus t_j, its time tag (the lag the flight computer sees)", "t_j -> set sent", &h.send_minus_tj},
  };
  std::printf("\n%-22s %9s %9s %9s %9s %9s %9s   (us)\n", "histogram", "count", "min", "median", "p99", "p99.9", "max");
  for (const auto& n : hs) print_row(n.name, n.h->summary());
  if (have_cyc) print_row("cyclictest", cyc);
  if (at_out.parsed) print_row("cyclictest_output", at_out.summary);
  std::printf("\nwhat each histogram measures (all on CLOCK_MONOTONIC, so none can be negative):\n");
  for (const auto& n : hs) std::printf("  %-20s %s\n", n.name, n.what);
  if (have_cyc) std::printf("  %-20s %s\n", "cyclictest", "cyclictest's own wake-up lateness, same CPU, priority and period as acquisition");
  if (at_out.parsed) std::printf("  %-20s %s\n", "cyclictest_output", "cyclictest's own wake-up lateness, same CPU, priority and period as output");
  const LatencySummary wake = h.trigger_wake.summary();
  if (have_cyc)
    std::printf("trigger_wake / cyclictest: median %.2fx, p99 %.2fx, p99.9 %.2fx, max %.2fx\n", ratio(wake.median_us, cyc.median_us),
                ratio(wake.p99_us, cyc.p99_us), ratio(wake.p999_us, cyc.p999_us), ratio(wake.max_us, cyc.max_us));
  if (at_out.parsed) {
    const double deadline_us = send_deadline_us(cfg);
    std::printf("sends later than %.0f us after t_j: %llu of %llu; cyclictest_output wake-ups as late: %llu of %llu\n",
                deadline_us, static_cast<unsigned long long>(r.counters.deadline_misses),
                static_cast<unsigned long long>(r.counters.output_cycles),
                static_cast<unsigned long long>(count_at_least(at_out.bins, deadline_us)),
                static_cast<unsigned long long>(at_out.summary.count));
  }

  write_report_json(o.report_json, r, hs, at_acq, at_out, send_deadline_us(cfg));
  write_plot(o.plot_png, hs, {&at_acq, &at_out});
  std::printf("report: %s, plot: %s\n", o.report_json.c_str(), o.plot_png.c_str());
  return 0;
}

Subcommand add_latency_subcommand(CLI::App& parent) {
  auto* lat = parent.add_subcommand("latency", "run the live daemon and report its latencies");
  auto o = std::make_shared<LatencyOptions>();
  lat->add_option("--config", o->run.config_path, "config TOML (default: the built-in default)");
  lat->add_option("--duration", o->run.duration_s, "seconds to run (default 60)")->check(seconds_check());
  lat->add_flag("--require-rt", o->run.require_rt, "refuse to start without real-time privileges");
  lat->add_option("--set", o->run.overrides, "KEY=VALUE: set one config key on top of the config (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  lat->add_option("--report", o->report_json, "JSON report to write")->capture_default_str();
  lat->add_option("--plot", o->plot_png, "histogram PNG to write")->capture_default_str();
  lat->add_flag("--cyclictest", o->cyclictest, "run cyclictest beside it (same CPU, priority and period as acquisition)");
  lat->add_flag("--cyclictest-output", o->cyclictest_output,
                "run cyclictest beside the output thread too (its CPU, priority and period): how often this machine "
                "keeps such a thread off the CPU past run.send_deadline_s, beside the sends that missed it");
  return {lat, [o] { return run_latency_command(*o); }};
}

}  // namespace orientd
