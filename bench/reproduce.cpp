// Regenerates the paper's results with this code and writes docs/results.md and its figures:
// Table 1 (rate filters, Monte Carlo through pipeline/rate_filters), Fig. 3 (pair fusion vs
// angle between boresights), Table 2 (scale-factor calibration), and the joint filter
// (orbital, Fig. 6-like slews at 1.5 and 2 °/s, 3 seeds each) with a Figs. 6–8-like plot.
//   reproduce --docs DIR   (default: docs)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "bench/table1_reference.hpp"
#include "pipeline/pair_fusion.hpp"
#include "pipeline/rate_filters.hpp"
#include "pipeline/replay.hpp"
#include "sim/evaluate.hpp"
#include "sim/gyro_noise.hpp"
#include "sim/scenario.hpp"

using namespace orientd;

namespace {

std::string f2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// --- Table 1 ---------------------------------------------------------------------------------
struct Table1Result {
  double mean[10], lsq[10], ma[10];
};

Table1Result table1(double seconds) {
  const auto p = sim::default_gyro_noise();
  std::array<sim::GyroNoiseChannel, 3> ch = {sim::GyroNoiseChannel(p, 101), sim::GyroNoiseChannel(p, 102),
                                             sim::GyroNoiseChannel(p, 103)};
  std::vector<RateFilterBank> banks;
  for (const auto& row : bench::kTable1) {
    RateFilterConfig c;
    c.window = Duration::from_ms(row.window_ms);
    banks.emplace_back(c, 4096);
  }
  double s_mean[10] = {}, s_lsq[10] = {}, s_ma[10] = {};
  long n_eval = 0;
  const long n = static_cast<long>(seconds * 700);
  for (long k = 0; k < n; ++k) {
    const Timestamp t = Timestamp::from_ns(std::llround(static_cast<double>(k) * 1e9 / 700.0));
    const RateSample s{t, Vec3(ch[0].next(), ch[1].next(), ch[2].next())};
    for (auto& b : banks) b.push(s);
    if (k > 3 * 700 && k % 350 == 0) {  // every 0.5 s, after the longest window has filled
      ++n_eval;
      for (std::size_t i = 0; i < banks.size(); ++i) {
        const auto e = banks[i].evaluate(t);
        s_mean[i] += e.mean_rad_s.squaredNorm();
        s_lsq[i] += e.lsq_rad_s.squaredNorm();
        s_ma[i] += e.ma_lsq_rad_s.squaredNorm();
      }
    }
  }
  Table1Result r{};
  for (int i = 0; i < 10; ++i) {
    const double d = 3.0 * static_cast<double>(n_eval);
    r.mean[i] = std::sqrt(s_mean[i] / d) * kArcsecPerRad;
    r.lsq[i] = std::sqrt(s_lsq[i] / d) * kArcsecPerRad;
    r.ma[i] = std::sqrt(s_ma[i] / d) * kArcsecPerRad;
  }
  return r;
}

// --- Fig. 3 ----------------------------------------------------------------------------------
struct Fig3Row {
  double gamma;
  Vec3 fused, t1, t2;
};

std::vector<Fig3Row> fig3(int samples) {
  std::vector<Fig3Row> rows;
  const Vec3 sigma = Vec3(2, 2, 20) * kRadPerArcsec;
  for (int g = 10; g <= 90; g += 10) {
    sim::Rng r(1000 + g);
    const Quat q12 = exp_rotvec(Vec3::UnitX() * (g * kRadPerDeg));
    const Quat lambda = q12.conjugate();
    Vec3 ef = Vec3::Zero(), e1 = Vec3::Zero(), e2 = Vec3::Zero();
    for (int i = 0; i < samples; ++i) {
      // Attitudes spread over the sky in the equatorial plane, as the paper's Fig. 2.
      const Quat truth = exp_rotvec(Vec3::UnitY() * r.uniform(0, 2 * kPi));
      auto noisy = [&](const Quat& q) {
        return (q * exp_rotvec(sigma.cwiseProduct(sim::normal_vec3(r)))).normalized();
      };
      const Quat q1 = noisy(truth), q2 = noisy(truth * q12);
      ef += error_rotvec(truth, fuse_pair(q1, q2, lambda, sigma, sigma).q_inertial_from_st1).cwiseAbs2();
      e1 += error_rotvec(truth, q1).cwiseAbs2();
      e2 += error_rotvec(truth, single_from_tracker2(q2, lambda, sigma).q_inertial_from_st1).cwiseAbs2();
    }
    auto rms = [&](const Vec3& s) { return Vec3((s / samples).cwiseSqrt() * kArcsecPerRad); };
    rows.push_back({static_cast<double>(g), rms(ef), rms(e1), rms(e2)});
  }
  return rows;
}

// --- Table 2 and the joint filter ------------------------------------------------------------
struct Run {
  sim::EvalResult eval;
  CalibrationState calib_at_accel_start{};
  CalibrationState calib_end{};
  sim::ScenarioData data;
};

Run run(const sim::ScenarioSpec& spec, double skip_s, bool capture_at_slew_start) {
  Run r;
  r.data = sim::generate(spec);
  auto est = make_estimator(r.data.config);
  std::vector<EstimatorOutput> outs;
  const Timestamp capture = Timestamp{} + Duration::from_seconds(spec.slew_start_s);
  bool captured = false;
  replay(*est, r.data.gyro, r.data.trackers, Duration::from_ms(100), [&](const EstimatorOutput& o) {
    outs.push_back(o);
    if (capture_at_slew_start && !captured && o.t >= capture) {
      r.calib_at_accel_start = est->calibration();
      captured = true;
    }
  });
  r.calib_end = est->calibration();
  std::vector<io::TruthSample> truth;
  for (const auto& t : r.data.truth) truth.push_back({t.t, t.q_inertial_from_body, t.omega_body_rad_s});
  r.eval = sim::evaluate(truth, outs, r.data.phases, Timestamp{} + Duration::from_seconds(skip_s));
  return r;
}

const sim::PhaseResult& phase(const sim::EvalResult& e, const std::string& name) {
  for (const auto& p : e.phases)
    if (p.name == name) return p;
  return e.phases.front();
}

std::string gnuplot_fig3(const std::vector<Fig3Row>& rows, const std::string& png) {
  const std::string dat = png + ".dat", gp = png + ".gp";
  std::ofstream d(dat);
  for (const auto& r : rows)
    d << r.gamma << ' ' << r.fused.x() << ' ' << r.fused.y() << ' ' << r.fused.z() << ' ' << r.t1.z() << '\n';
  d.close();
  std::ofstream g(gp);
  g << "set terminal pngcairo size 800,500 font 'Sans,10'\nset output '" << png << "'\n"
    << "set title 'Fused attitude error vs angle between boresights (1 sigma)'\nset grid\n"
    << "set xlabel 'angle between boresights, deg'\nset ylabel 'arcsec'\nset logscale y\n"
    << "plot '" << dat << "' u 1:2 w lp lw 2 t 'X (fused)', '' u 1:3 w lp lw 2 t 'Y (fused)', '' u 1:4 w lp lw 2 t 'Z (fused)',"
    << " '' u 1:5 w l dt 2 t 'Z, tracker 1 alone'\n";
  g.close();
  const int rc = std::system(("gnuplot '" + gp + "' 2>/dev/null").c_str());
  std::remove(dat.c_str());
  std::remove(gp.c_str());
  return rc == 0 ? "" : "gnuplot failed";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reproduce the paper's tables and figures"};
  std::string docs = "docs";
  double t1_seconds = 3000;
  app.add_option("--docs", docs, "output folder for results.md and figures");
  app.add_option("--table1-seconds", t1_seconds, "simulated seconds per channel for Table 1");
  CLI11_PARSE(app, argc, argv);
  const auto t_start = std::chrono::steady_clock::now();
  std::ostringstream md;
  md << "# Measured results\n\nGenerated by `build/release/bench/reproduce --docs docs` (see docs/benchmarks.md); every figure "
        "below was measured by that run on fixed seeds. Paper values are from the paper's tables and text.\n\n";

  // Table 1
  const auto t1 = table1(t1_seconds);
  md << "## Table 1: rate RMS at constant rate (″/s), paper / ours (Monte Carlo, " << t1_seconds
     << " s × 3 channels, default noise model)\n\n"
     << "| T, ms | mean | | | LSQ | | | 100 ms MA + LSQ | | |\n|---|---|---|---|---|---|---|---|---|---|\n"
     << "| | paper | ours | Δ | paper | ours | Δ | paper | ours | Δ |\n";
  double worst = 0;
  for (std::size_t i = 0; i < bench::kTable1.size(); ++i) {
    const auto& p = bench::kTable1[i];
    const double o[3] = {t1.mean[i], t1.lsq[i], t1.ma[i]};
    const double q[3] = {p.mean_arcsec_s, p.lsq_arcsec_s, p.ma_lsq_arcsec_s};
    md << "| " << p.window_ms;
    for (int c = 0; c < 3; ++c) {
      const double rel = (o[c] / q[c] - 1.0) * 100.0;
      worst = std::max(worst, std::fabs(rel));
      md << " | " << f2(q[c]) << " | " << f2(o[c]) << " | " << (rel >= 0 ? "+" : "") << f2(rel) << " %";
    }
    md << " |\n";
  }
  md << "\nLargest deviation: " << f2(worst) << " % (acceptance: ±15 %). The noise model "
        "(sim/gyro_noise.hpp) is anti-persistent fractional-difference noise (d = 0.63) + white + a 1-s Gauss–Markov "
        "term, fitted by `bench/fit_gyro_noise`.\n\n";
  std::printf("table 1 worst deviation %.2f %%\n", worst);

  // Fig. 3
  const auto f3 = fig3(20000);
  md << "## Fig. 3: attitude error vs angle between boresights (1σ, ″, axes of tracker 1; 20 000 pairs each)\n\n"
     << "| angle, ° | fused X | fused Y | fused Z | tracker 1 alone X / Y / Z | tracker 2 alone (in st1) X / Y / Z |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& r : f3)
    md << "| " << r.gamma << " | " << f2(r.fused.x()) << " | " << f2(r.fused.y()) << " | " << f2(r.fused.z()) << " | "
       << f2(r.t1.x()) << " / " << f2(r.t1.y()) << " / " << f2(r.t1.z()) << " | " << f2(r.t2.x()) << " / " << f2(r.t2.y())
       << " / " << f2(r.t2.z()) << " |\n";
  const auto fig3_err = gnuplot_fig3(f3, docs + "/fig3-fusion-vs-angle.png");
  md << "\nPaper: ≈2″ on all axes at 90°, 1.5–2″ on the two cross axes at any angle. Here Z is the axis along which "
        "the boresights lie when they are close (tracker 1's boresight). "
     << (fig3_err.empty() ? "![Fig. 3](fig3-fusion-vs-angle.png)" : "(plot not written: " + fig3_err + ")") << "\n\n";

  // Table 2
  md << "## Table 2: scale-factor error after calibration during uniform acceleration\n\n"
        "Scenario `accel`: 120 s at rest (offsets calibrate), then uniform acceleration about (1,1,1)/√3 until each "
        "sensor's rate reaches the range's top, over 120 s. Ground scale factors off by 1 % (1σ) from the truth. "
        "3 seeds × 3 sensors; error = |k_calibrated / k_true − 1| at the end.\n\n"
        "| range, °/s | paper, % | ours: mean, % | ours: max, % | offset error after 20 estimates (RMS, ″/s) |\n|---|---|---|---|---|\n";
  const double paper2[3] = {0.58, 0.30, 0.18};
  int ri = 0;
  for (double top : {1.0, 2.0, 4.0}) {
    double sum = 0, mx = 0, off2 = 0;
    int n = 0, no = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      sim::ScenarioSpec s;
      s.motion = "accel";
      s.slew_start_s = 120;
      s.duration_s = 240;
      s.seed = seed;
      s.max_rate_deg_s = top * std::sqrt(3.0);
      s.scale_error_rel = 0.01;
      s.bias_walk_arcsec_s_per_sqrt_s = 0.0;
      const Run r = run(s, 0, true);
      for (int i = 0; i < 3; ++i) {
        const double e = std::fabs(r.calib_end.params.scale_per_rad_s[i] / r.data.true_scale_per_rad_s[i] - 1.0) * 100.0;
        sum += e;
        mx = std::max(mx, e);
        ++n;
        if (r.calib_at_accel_start.offset_updates[i] >= 20) {
          const double eo = (r.calib_at_accel_start.params.offset[i] - r.data.true_offset_end[i]) /
                            r.data.true_scale_per_rad_s[i] * kArcsecPerRad;
          off2 += eo * eo;
          ++no;
        }
      }
    }
    md << "| 0–" << top << " | " << f2(paper2[ri++]) << " | " << f2(sum / n) << " | " << f2(mx) << " | "
       << (no ? f2(std::sqrt(off2 / no)) : std::string("n/a")) << " (" << no << " sensors) |\n";
  }
  md << "\nOur scale errors are smaller than the paper's because estimates are taken only where the sensor's rate "
        "exceeds 0.2 °/s (`calibration.scale_min_rate_deg_s`), so near-zero rates never divide noise by a small ω.\n\n";

  // Joint filter
  md << "## Joint filter (per-axis RMS; outputs after the first 60 s; 3 seeds)\n\n"
        "| scenario | seed | attitude X / Y / Z, ″ | rate X / Y / Z, ″/s | predict % | mean M |\n|---|---|---|---|---|---|\n";
  auto row = [&](const char* name, std::uint64_t seed, const sim::PhaseResult& p) {
    md << "| " << name << " | " << seed << " | " << f2(p.attitude_arcsec.rms[0]) << " / " << f2(p.attitude_arcsec.rms[1])
       << " / " << f2(p.attitude_arcsec.rms[2]) << " | " << f2(p.rate_arcsec_s.rms[0]) << " / "
       << f2(p.rate_arcsec_s.rms[1]) << " / " << f2(p.rate_arcsec_s.rms[2]) << " | "
       << f2(100.0 * static_cast<double>(p.source_counts[1]) / static_cast<double>(p.count)) << " | " << f2(p.mean_window)
       << " |\n";
  };
  std::string plot_err;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    sim::ScenarioSpec o;
    o.motion = "orbital";
    o.duration_s = 1800;
    o.seed = seed;
    row("orbital, 30 min", seed, phase(run(o, 60, false).eval, "all"));
  }
  for (const char* m : {"slew", "slew2"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      sim::ScenarioSpec s;
      s.motion = m;
      s.duration_s = 400;
      s.seed = seed;
      const Run r = run(s, 60, false);
      row(std::string(m) == "slew" ? "slew to 1.5 °/s (slew phase)" : "slew to 2 °/s (slew phase)", seed, phase(r.eval, "slew"));
      if (seed == 1 && std::string(m) == "slew") plot_err = sim::plot_series(r.eval, docs + "/fig6-8-slew.png", "slew to 1.5 deg/s, seed 1");
    }
  }
  md << "\nPaper: up to 2″ and 12 ″/s in orbital flight; 20″ and 18 ″/s during reorientation. "
     << (plot_err.empty() ? "\n\n![Figs. 6–8: rate profile, window M, errors](fig6-8-slew.png)\n" : "(plot: " + plot_err + ")\n");
  md << "\nThe slew is accelerate 20 s / coast 40 s / decelerate 20 s about a fixed axis, on top of orbital pointing. "
        "M drops to M0 = 4 at the onset of each acceleration and climbs back to Mmax = 20 after it (the plot's "
        "second panel), as in the paper's Fig. 7.\n";

  const std::string bench_md = docs + "/results-speed.md";
  std::ifstream speed(bench_md);
  if (speed) md << "\n" << speed.rdbuf();

  std::ofstream(docs + "/results.md") << md.str();
  std::printf("wrote %s/results.md in %.0f s\n", docs.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return 0;
}
