// Joint vs kalman on the accuracy scenarios (the daemon's feed rule, the simulator's default
// errors, 5 seeds pooled), with each run's compute time: the side-by-side table of
// docs/results.md.
//   compare_estimators [--kind joint|kalman|both] [--only NAME,...] [--seeds N] [tuning overrides]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <functional>
#include <string>
#include <vector>

#include "sim/consistency.hpp"
#include "sim/pooled.hpp"

using namespace orientd;

namespace {

struct Scenario {
  std::string name;
  std::function<sim::ScenarioSpec(std::uint64_t)> make;
  std::string phase;
  double skip_s;
};

sim::ScenarioSpec base(const std::string& motion, double duration_s, std::uint64_t seed) {
  sim::ScenarioSpec s;
  s.motion = motion;
  s.duration_s = duration_s;
  s.seed = seed;
  return s;
}

// The plots over time that scripts/plot-estimators draws from --dump (seed 1).
constexpr const char* kPlots =
    "\nOver time, seed 1 (`scripts/plot-estimators`): the total error of every output and the 1σ each kind stated "
    "with it. On the slew the kalman kind's rate is an order of magnitude better than the joint kind's outside the "
    "manoeuvres and better inside them too, except in the second after each step of the acceleration, before its "
    "detector has seen it; its stated rate 1σ rises with the onset, a few tenths of a second late.\n\n"
    "![joint vs kalman, slew to 2 °/s](estimators-slew2.png)\n\n"
    "![joint vs kalman, orbital flight with the attitude-control residual](estimators-orbital_jitter.png)\n";

std::vector<Scenario> scenarios() {
  std::vector<Scenario> v;
  v.push_back({"orbital", [](std::uint64_t k) { return base("orbital", 1800, k); }, "all", 120});
  v.push_back({"orbital_lambda60", [](std::uint64_t k) {
                 auto s = base("orbital", 1800, k);
                 s.lambda_ground_error_arcsec = 60.0 / std::sqrt(3.0);
                 return s;
               }, "all", 120});
  v.push_back({"orbital_offset0.5", [](std::uint64_t k) {
                 auto s = base("orbital", 1800, k);
                 s.tracker2_offset_s = 0.5;
                 return s;
               }, "all", 120});
  v.push_back({"orbital_jitter", [](std::uint64_t k) { return base("orbital_jitter", 1800, k); }, "all", 120});
  v.push_back({"slew1.5", [](std::uint64_t k) { return base("slew", 300, k); }, "slew", 0});
  v.push_back({"slew2", [](std::uint64_t k) { return base("slew2", 300, k); }, "slew", 0});
  v.push_back({"outliers3%", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.outlier_probability = 0.03;
                 return s;
               }, "all", 120});
  v.push_back({"dropout30s", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.dropout_start_s = 300;
                 s.dropout_length_s = 30;
                 return s;
               }, "all", 120});
  v.push_back({"tracker2_dead", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.tracker2_dead_after_s = 200;
                 return s;
               }, "dead2", 60});
  v.push_back({"offset_step100", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.gyro_steps.push_back({300.0, 0, 100.0 * kRadPerArcsec});
                 return s;
               }, "all", 120});
  v.push_back({"mount_shift", [](std::uint64_t k) {
                 auto s = base("orbital", 900, k);
                 s.tracker2_shift_at_s = 300;
                 s.tracker2_shift_arcsec = Vec3(30.0, 30.0, 30.0);
                 return s;
               }, "shifted", 0});
  v.push_back({"gap1s", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.gyro_gaps.push_back({300.0, 1.0});
                 return s;
               }, "all", 120});
  v.push_back({"gap10s", [](std::uint64_t k) {
                 auto s = base("orbital", 600, k);
                 s.gyro_gaps.push_back({300.0, 10.0});
                 return s;
               }, "all", 120});
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"joint vs kalman on the accuracy scenarios"};
  std::string kind = "both", only;
  int seeds = 5;
  bool show_counters = false;
  std::string dump, docs;
  // Kalman tuning overrides (units as in the config keys).
  KalmanConfig kc;
  double detect_nis = kc.detect_nis, accel_quiet = kc.accel_sigma_quiet_rad_s2 * kArcsecPerRad, accel_tau = kc.accel_tau_s,
         jerk_man = kc.jerk_manoeuvre_rad_s3_sqrt_hz * kArcsecPerRad, rate_noise = kc.rate_noise_1s_rad_s * kArcsecPerRad,
         accel_noise = kc.accel_noise_rad_s2_sqrt_hz * kArcsecPerRad, gm = kc.gm_sigma_rad_s * kArcsecPerRad;
  app.add_option("--detect-nis", detect_nis);
  int detect_confirm = kc.detect_confirm_blocks;
  app.add_option("--detect-confirm", detect_confirm, "blocks in a row above --detect-nis")->check(CLI::Range(1, 64));
  double detect_window = kc.detector_window.to_seconds(), hold = kc.manoeuvre_hold.to_seconds();
  app.add_option("--detect-window", detect_window, "s");
  double block_s = kc.block.to_seconds(), scale0 = kc.scale_sigma0_rel;
  app.add_option("--scale-sigma0", scale0);
  app.add_option("--block", block_s, "s");
  app.add_option("--hold", hold, "s");
  app.add_option("--accel-quiet", accel_quiet, "arcsec/s^2 RMS");
  app.add_option("--accel-tau", accel_tau, "s");
  app.add_option("--jerk-manoeuvre", jerk_man, "arcsec/s^3/sqrt(Hz)");
  app.add_option("--rate-noise", rate_noise, "arcsec/s, 1 s mean");
  app.add_option("--accel-noise", accel_noise, "arcsec/s^2/sqrt(Hz)");
  app.add_option("--gm", gm, "arcsec/s");
  int shortest_window = PredictorConfig{}.shortest_window;
  app.add_option("--shortest-window", shortest_window,
                 "joint kind: predictor.shortest_window (0: the paper's single prediction window)");
  double residual_rms_arcsec = PredictorConfig{}.residual_rms_rad * kArcsecPerRad, residual_band_hz = PredictorConfig{}.residual_band_hz;
  app.add_option("--residual-rms", residual_rms_arcsec,
                 "joint kind: predictor.residual_rms_arcsec, the control residual its residual model assumes (0: none)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--residual-band", residual_band_hz, "joint kind: predictor.residual_band_hz, that residual's bandwidth")
      ->check(CLI::Range(0.01, 1.0));
  double tracker_lf = -1.0;
  app.add_option("--tracker-lf", tracker_lf,
                 "simulator: 1 sigma of the trackers' slowly varying error, arcsec (default: the simulator's); 0 shows how much "
                 "of the attitude error it makes");
  double gyro_lost = -1.0;
  app.add_option("--gyro-lost", gyro_lost, "simulator: probability that a rate-sensor sample is missing (default: the simulator's)")
      ->check(CLI::Range(0.0, 0.5));
  double gyro_noise_scale = 1.0, tracker_noise_scale = 1.0;
  std::vector<double> gyro_noise_parts{1.0, 1.0, 1.0};
  app.add_option("--gyro-noise-parts", gyro_noise_parts,
                 "simulator: the rate-sensor noise model's parts times these (white, anti-persistent, Gauss-Markov): another "
                 "shape than the one the estimators are configured for")
      ->expected(3);
  app.add_option("--gyro-noise-scale", gyro_noise_scale,
                 "simulator: the rate sensors' noise times this (0 shows how much of the error it makes; the estimators' noise model is unchanged)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tracker-noise-scale", tracker_noise_scale,
                 "simulator: the trackers' white noise times this, and the 1 sigma the estimators are told (> 0)")
      ->check(CLI::PositiveNumber);
  app.add_option("--kind", kind, "joint, kalman or both")->check(CLI::IsMember({"joint", "kalman", "both"}));
  app.add_option("--only", only, "run only these scenarios (names, comma-separated)");
  app.add_option("--seeds", seeds, "seeds 1..N")->check(CLI::Range(1, 20));
  app.add_option("--dump", dump, "write each output's error and 1 sigma (t, err xyz ″, sigma xyz ″, rate err xyz ″/s, sigma) of the last run here");
  app.add_option("--docs", docs, "also write DIR/results-kalman.md (the side-by-side table; appended to results.md by reproduce)");
  app.add_flag("--counters", show_counters, "print the estimator's non-zero counters after each run");
  bool restart = false;
  app.add_flag("--restart", restart,
               "each seed run twice: the figures are the second run's, started from the state the first ended with (calibration, "
               "Lambda, the rate sensors' measured noise), as the daemon restores its state file");
  CLI11_PARSE(app, argc, argv);
  std::vector<std::uint64_t> seed_list;
  for (int k = 1; k <= seeds; ++k) seed_list.push_back(static_cast<std::uint64_t>(k));
  std::ostringstream md;
  md << "## Joint vs kalman on every scenario (per-axis RMS, " << seeds << " seeds pooled)\n\nGenerated by "
        "`bench/compare_estimators --docs docs` (the figures do not depend on the build type; the cost column does): the "
        "daemon's feed rule, the simulator's default errors (wider than either estimator assumes), seeds 1–"
     << seeds << ". NEES: the mean normalised estimation error squared of the attitude and of the rate against the "
        "estimator's own 1σ (3 degrees of freedom: a consistent estimator averages 3; the joint estimator "
        "fills it from its fit). Lag: the effective lag of the output, from regressing the attitude error on the body "
        "rate (error ≈ −ω·τ; sim/consistency.hpp) over the slew's coast at constant rate (during the acceleration the "
        "motion model's error grows with the rate too), mean of the seeds ± the regression's 1σ, in ms; negative: ahead "
        "of the truth. At constant rate a lag cannot be told from a constant attitude error along the slew axis (Λ "
        "about tracker 1's boresight, the trackers' slow error), so one seed's figure can be ±0.5 ms off the mean. "
        "Cost: wall time per simulated run on this machine (one run, both kinds in it). Phases: \"all\" "
        "is the whole run; slews are evaluated over the slew; a dead tracker from 30 s after its death; a mount shift (tracker 2's mounting turned by 30″ about each axis at 300 s of 900) from 30 s after it.\n\n"
        "| scenario | phase | kind | attitude X / Y / Z, ″ | rate X / Y / Z, ″/s | NEES attitude / rate | lag, ms | s per run |\n"
        "|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> kinds = kind == "both" ? std::vector<std::string>{"joint", "kalman"} : std::vector<std::string>{kind};
  std::printf("%-20s %-7s %21s %21s %9s %13s %16s\n", "scenario", "kind", "attitude ″ x/y/z", "rate ″/s x/y/z", "s/run",
              "NEES att/rate", "lag ms (±1σ)");
  for (const auto& sc : scenarios()) {
    if (!only.empty() && ("," + only + ",").find("," + sc.name + ",") == std::string::npos) continue;
    for (const auto& k : kinds) {
      const auto t0 = std::chrono::steady_clock::now();
      double nees_att = 0, nees_rate = 0, lag_ms = 0, lag_se2 = 0;
      const auto p = sim::run_pooled(seed_list, [&](std::uint64_t seed) {
        auto s = sc.make(seed);
        if (tracker_lf >= 0.0) s.tracker_lf_sigma_arcsec = tracker_lf;
        if (gyro_lost >= 0.0) s.gyro_missing_probability = gyro_lost;
        s.noise = sim::scaled(s.noise, gyro_noise_scale);
        s.noise.white_sigma_rad_s *= gyro_noise_parts[0];
        s.noise.fd_sigma_rad_s *= gyro_noise_parts[1];
        s.noise.gm_sigma_rad_s *= gyro_noise_parts[2];
        s.tracker_sigma_arcsec *= tracker_noise_scale;
        s.base_config.kind = k;
        s.base_config.predictor.shortest_window = shortest_window;
        s.base_config.predictor.residual_rms_rad = residual_rms_arcsec * kRadPerArcsec;
        s.base_config.predictor.residual_band_hz = residual_band_hz;
        auto& c = s.base_config.kalman;
        c.detect_nis = detect_nis;
        c.detect_confirm_blocks = detect_confirm;
        c.detector_window = Duration::from_seconds(detect_window);
        c.block = Duration::from_seconds(block_s);
        c.scale_sigma0_rel = scale0;
        c.manoeuvre_hold = Duration::from_seconds(hold);
        c.accel_sigma_quiet_rad_s2 = accel_quiet * kRadPerArcsec;
        c.accel_tau_s = accel_tau;
        c.jerk_manoeuvre_rad_s3_sqrt_hz = jerk_man * kRadPerArcsec;
        c.rate_noise_1s_rad_s = rate_noise * kRadPerArcsec;
        c.accel_noise_rad_s2_sqrt_hz = accel_noise * kRadPerArcsec;
        c.gm_sigma_rad_s = gm * kRadPerArcsec;
        if (restart) {
          const auto first = sim::run_scenario(s, sc.skip_s);
          s.restored = PersistentState{first.calibration_end, first.lambda_end};
        }
        return s;
      }, sc.phase, sc.skip_s, [&](const sim::ScenarioRun& r) {
        const auto c = sim::consistency(r.data.truth, r.outputs, r.data.phases, sc.phase, Timestamp{} + Duration::from_seconds(sc.skip_s));
        nees_att += c.attitude_nees / seeds;
        nees_rate += c.rate_nees / seeds;
        // Over a slew's coast (constant rate): during the acceleration the motion model's error grows
        // with the rate too and would read as lag.
        const std::string lag_phase = sc.phase == "slew" ? "coast" : sc.phase;
        const auto lag = sim::effective_lag(r.data.truth, r.outputs, r.data.phases, lag_phase, Timestamp{} + Duration::from_seconds(sc.skip_s));
        lag_ms += 1e3 * lag.lag_s / seeds;
        lag_se2 += 1e6 * lag.standard_error_s * lag.standard_error_s / (static_cast<double>(seeds) * seeds);
        if (!dump.empty()) {
          std::FILE* f = std::fopen(dump.c_str(), "w");
          std::size_t ti = 0;
          for (const auto& o : r.outputs) {
            while (ti < r.data.truth.size() && r.data.truth[ti].t < o.t) ++ti;
            if (ti == r.data.truth.size() || r.data.truth[ti].t != o.t || o.source == OutputSource::kNone) continue;
            const auto& tr = r.data.truth[ti];
            const Vec3 e = error_rotvec(tr.q_inertial_from_body, o.q_inertial_from_body) * kArcsecPerRad;
            const Vec3 sa = o.sigma_attitude_rad * kArcsecPerRad;
            const Vec3 er = (o.omega_body_rad_s - tr.omega_body_rad_s) * kArcsecPerRad;
            const Vec3 sr = o.sigma_rate_rad_s * kArcsecPerRad;
            std::fprintf(f, "%.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %d %u\n", o.t.to_seconds(), e.x(), e.y(),
                         e.z(), sa.x(), sa.y(), sa.z(), er.x(), er.y(), er.z(), sr.x(), sr.y(), sr.z(), static_cast<int>(o.source), o.flags);
          }
          std::fclose(f);
        }
        if (!show_counters) return;
        std::printf("  counters:");
#define ORIENTD_PRINT_COUNTER(name) \
  if (r.counters.name != 0) std::printf(" %s=%llu", #name, static_cast<unsigned long long>(r.counters.name));
        ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_PRINT_COUNTER)
#undef ORIENTD_PRINT_COUNTER
        std::printf("\n  scale k/k_true - 1:");
        for (int i = 0; i < 3; ++i) std::printf(" %.5f", r.calibration_end.params.scale_per_rad_s[i] / r.data.true_scale_per_rad_s[i] - 1.0);
        std::printf("  ground: ");
        for (int i = 0; i < 3; ++i) std::printf(" %.5f", r.data.config.gyro.sensors[i].scale_per_rad_s / r.data.true_scale_per_rad_s[i] - 1.0);
        const auto& n = r.calibration_end.rate_noise;
        std::printf("\n  rate-sensor noise measured: %.3f %.3f %.3f x the model's variance over %.0f s\n", n.variance_ratio[0],
                    n.variance_ratio[1], n.variance_ratio[2], n.measured_s);
      });
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / seeds;
      std::printf("%-20s %-7s %6.2f %6.2f %6.2f  %6.2f %6.2f %6.2f %9.2f %6.2f %6.2f %8.3f ± %.3f\n", sc.name.c_str(), k.c_str(),
                  p.attitude_arcsec[0], p.attitude_arcsec[1], p.attitude_arcsec[2], p.rate_arcsec_s[0], p.rate_arcsec_s[1],
                  p.rate_arcsec_s[2], secs, nees_att, nees_rate, lag_ms, std::sqrt(lag_se2));
      char nees[64], lag[64] = "-";
      std::snprintf(nees, sizeof nees, "%.2f / %.2f", nees_att, nees_rate);
      if (sc.phase == "slew") std::snprintf(lag, sizeof lag, "%.3f ± %.3f", lag_ms, std::sqrt(lag_se2));
      char row[360];
      std::snprintf(row, sizeof row, "| %s | %s from %.0f s | %s | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %s | %s | %.2f |\n",
                    sc.name.c_str(), sc.phase.c_str(), sc.skip_s, k.c_str(), p.attitude_arcsec[0], p.attitude_arcsec[1],
                    p.attitude_arcsec[2], p.rate_arcsec_s[0], p.rate_arcsec_s[1], p.rate_arcsec_s[2], nees, lag, secs);
      md << row;
      std::fflush(stdout);
    }
  }
  if (!docs.empty()) {
    md << kPlots;
    std::ofstream(docs + "/results-kalman.md") << md.str();
    std::printf("wrote %s/results-kalman.md\n", docs.c_str());
  }
}
