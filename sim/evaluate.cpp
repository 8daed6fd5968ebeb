#include "sim/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <unordered_set>

namespace orientd::sim {
namespace {

struct Acc {
  std::vector<double> v[4];
  void add(const Vec3& e) {
    for (int i = 0; i < 3; ++i) v[i].push_back(std::fabs(e[i]));
    v[3].push_back(e.norm());
  }
  AxisStats stats() {
    AxisStats s;
    for (int i = 0; i < 4; ++i) {
      auto& x = v[i];
      if (x.empty()) continue;
      double sq = 0;
      for (double a : x) sq += a * a;
      s.rms[i] = std::sqrt(sq / static_cast<double>(x.size()));
      std::sort(x.begin(), x.end());
      s.p95[i] = x[std::min(x.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(x.size()))) - 1)];
      s.max[i] = x.back();
    }
    return s;
  }
};

bool finite(const EstimatorOutput& o) {
  const Quat& q = o.q_inertial_from_body;
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) &&
         o.omega_body_rad_s.allFinite();
}

}  // namespace

EvalResult evaluate(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                    const std::vector<Phase>& phases_in, Timestamp skip_until) {
  EvalResult r;
  std::vector<Phase> phases;
  phases.push_back({"all", truth.empty() ? Timestamp{} : truth.front().t,
                    truth.empty() ? Timestamp{} : truth.back().t + Duration::from_ns(1)});
  phases.insert(phases.end(), phases_in.begin(), phases_in.end());
  std::vector<Acc> att(phases.size()), rate(phases.size());
  r.phases.resize(phases.size());
  for (std::size_t p = 0; p < phases.size(); ++p) r.phases[p].name = phases[p].name;

  std::unordered_set<std::int64_t> seen;
  std::size_t ti = 0;
  for (const auto& o : outputs) {
    ++r.outputs;
    if (!seen.insert(o.t.ns()).second) {
      ++r.duplicate;
      continue;
    }
    while (ti < truth.size() && truth[ti].t < o.t) ++ti;
    if (ti >= truth.size() || truth[ti].t != o.t) {
      ++r.off_grid;
      continue;
    }
    const auto& tr = truth[ti];
    ++r.matched;
    if (o.source == OutputSource::kNone) {  // no estimate to judge; a flight computer drops it too
      ++r.no_source;
      continue;
    }
    const bool ok = finite(o);
    if (!ok) ++r.non_finite;
    const Vec3 e_att = ok ? Vec3(error_rotvec(tr.q_inertial_from_body, o.q_inertial_from_body) * kArcsecPerRad)
                          : Vec3::Constant(1e9);
    const Vec3 e_rate = ok ? Vec3((o.omega_body_rad_s - tr.omega_body_rad_s) * kArcsecPerRad) : Vec3::Constant(1e9);
    r.series.push_back({o.t.to_seconds(), tr.omega_body_rad_s.norm() / kRadPerDeg, o.window, e_att.norm(), e_rate.norm(),
                        static_cast<int>(o.source)});
    if (o.t < skip_until) continue;
    for (std::size_t p = 0; p < phases.size(); ++p) {
      if (o.t < phases[p].start || o.t >= phases[p].end) continue;
      auto& pr = r.phases[p];
      ++pr.count;
      pr.all_finite = pr.all_finite && ok;
      att[p].add(e_att);
      rate[p].add(e_rate);
      ++pr.source_counts[static_cast<int>(o.source) & 3];
      pr.mean_window += o.window;
    }
  }
  for (std::size_t p = 0; p < phases.size(); ++p) {
    r.phases[p].attitude_arcsec = att[p].stats();
    r.phases[p].rate_arcsec_s = rate[p].stats();
    if (r.phases[p].count) r.phases[p].mean_window /= static_cast<double>(r.phases[p].count);
  }
  // Missing: truth instants (the output grid) with no output at all.
  for (const auto& tr : truth)
    if (!seen.count(tr.t.ns())) ++r.missing;
  if (!outputs.empty()) {
    const auto [lo, hi] = std::minmax_element(outputs.begin(), outputs.end(),
                                              [](const EstimatorOutput& a, const EstimatorOutput& b) { return a.t < b.t; });
    for (const auto& tr : truth) r.expected += tr.t >= lo->t && tr.t <= hi->t;
  }
  return r;
}

const PhaseResult& find_phase(const EvalResult& r, const std::string& name) {
  for (const auto& p : r.phases)
    if (p.name == name) return p;
  static const PhaseResult none;  // count 0: a misspelt phase cannot pass as the whole run
  return none;
}

std::string format_report(const EvalResult& r) {
  std::string s;
  char b[512];
  std::snprintf(b, sizeof b,
                "outputs %zu  matched %zu of %zu expected  missing %zu  duplicate %zu  off-grid %zu  non-finite %zu  "
                "no source %zu (not in the statistics)\n",
                r.outputs, r.matched, r.expected, r.missing, r.duplicate, r.off_grid, r.non_finite, r.no_source);
  s += b;
  for (const auto& p : r.phases) {
    if (p.count == 0) {  // zeros would read as a perfect estimate
      std::snprintf(b, sizeof b, "phase %-8s n=0      no output with a source after --skip in this phase\n", p.name.c_str());
      s += b;
      continue;
    }
    const double n = static_cast<double>(p.count);
    std::snprintf(b, sizeof b,
                  "phase %-8s n=%-6zu source predict %.1f%% gyro %.1f%% single %.1f%%  mean M %.1f\n",
                  p.name.c_str(), p.count, 100.0 * static_cast<double>(p.source_counts[1]) / n,
                  100.0 * static_cast<double>(p.source_counts[2]) / n, 100.0 * static_cast<double>(p.source_counts[3]) / n,
                  p.mean_window);
    s += b;
    auto row = [&](const char* what, const AxisStats& a, const char* unit) {
      std::snprintf(b, sizeof b,
                    "  %-8s %-5s RMS x %7.2f y %7.2f z %7.2f total %7.2f | 95%% total %7.2f | max total %8.2f\n", what,
                    unit, a.rms[0], a.rms[1], a.rms[2], a.rms[3], a.p95[3], a.max[3]);
      s += b;
    };
    row("attitude", p.attitude_arcsec, "\"");
    row("rate", p.rate_arcsec_s, "\"/s");
  }
  return s;
}

io::Parsed<std::vector<Phase>> read_phases_csv(const std::string& path) {
  io::Parsed<std::vector<Phase>> p;
  std::ifstream in(path);
  if (!in) {
    p.status = Status::failure(path + ": cannot open");
    return p;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) continue;
    const auto c1 = line.find(',');
    const auto c2 = c1 == std::string::npos ? std::string::npos : line.find(',', c1 + 1);
    Phase ph;
    if (c2 == std::string::npos || !io::parse_seconds(line.substr(c1 + 1, c2 - c1 - 1), ph.start) ||
        !io::parse_seconds(line.substr(c2 + 1), ph.end)) {
      p.status = Status::failure(path + ":" + std::to_string(n) + ": expected name,start_s,end_s");
      return p;
    }
    ph.name = line.substr(0, c1);
    p.value.push_back(ph);
  }
  return p;
}

void write_phases_csv(const std::string& path, const std::vector<Phase>& phases) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return;
  std::fputs("name,start_s,end_s\n", f);
  for (const auto& p : phases)
    std::fprintf(f, "%s,%s,%s\n", p.name.c_str(), io::format_seconds(p.start).c_str(), io::format_seconds(p.end).c_str());
  std::fclose(f);
}

std::string plot_series(const EvalResult& r, const std::string& png, const std::string& title) {
  // The paths and title go inside single quotes of a gnuplot script and a shell command.
  for (const std::string* s : {&png, &title})
    if (s->find_first_of("'\n\\") != std::string::npos) return "plot path and title may not contain ', \\ or newlines";
  if (r.series.empty())
    return "nothing to plot: no output with a source matched a truth row (see the counts above); no plot written";
  const std::string dat = png + ".dat";
  std::FILE* f = std::fopen(dat.c_str(), "w");
  if (!f) return "cannot write " + dat;
  for (const auto& p : r.series)
    std::fprintf(f, "%.3f %.6f %d %.4f %.4f %d\n", p.t_s, p.rate_deg_s, p.window, p.att_err_arcsec, p.rate_err_arcsec_s,
                 p.source);
  std::fclose(f);
  const std::string gp = png + ".gp";
  f = std::fopen(gp.c_str(), "w");
  if (!f) return "cannot write " + gp;
  std::fprintf(f,
               "set terminal pngcairo size 1000,900 font 'Sans,10'\nset output '%s'\nset multiplot layout 4,1 title '%s'\n"
               "set grid\nset xlabel 't, s'\nset ylabel '|w|, deg/s'\nplot '%s' u 1:2 w l lw 2 t 'rate (truth)'\n"
               "set ylabel 'M'\nset yrange [0:*]\nplot '%s' u 1:3 w steps lw 2 t 'window M'\n"
               "set ylabel 'arcsec'\nset autoscale y\nset logscale y\nplot '%s' u 1:4 w l t 'attitude error (total)'\n"
               "set ylabel 'arcsec/s'\nplot '%s' u 1:5 w l t 'rate error (total)'\nunset multiplot\n",
               png.c_str(), title.c_str(), dat.c_str(), dat.c_str(), dat.c_str(), dat.c_str());
  std::fclose(f);
  const std::string cmd = "gnuplot '" + gp + "' 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  std::remove(gp.c_str());
  std::remove(dat.c_str());
  if (rc != 0)
    return std::system("command -v gnuplot > /dev/null 2>&1") == 0 ? "gnuplot failed on " + png + " (run it by hand to see why); no plot written"
                                                                   : "gnuplot is not installed (apt install gnuplot-nox); no plot written";
  return {};
}

}  // namespace orientd::sim
