// orientd-sim: writes a seeded scenario as the SPEC's CSV files plus a config the daemon loads.
//   orientd-sim --motion slew --duration 400 --seed 1 --out DIR
// DIR gets gyro.csv, trackers.csv, truth.csv, phases.csv and config.toml.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "config/orientd_config.hpp"
#include "io/csv.hpp"
#include "sim/evaluate.hpp"
#include "sim/scenario.hpp"

using namespace orientd;

int main(int argc, char** argv) {
  CLI::App app{"orientd-sim: truth and sensor simulator"};
  app.set_version_flag("--version", "orientd-sim " ORIENTD_VERSION);
  sim::ScenarioSpec s;
  std::string out_dir;
  std::vector<std::string> steps, gaps;
  app.add_option("--motion", s.motion, "hold|orbital|orbital_jitter|constant|accel|slew|slew2")
      ->check(CLI::IsMember({"hold", "orbital", "orbital_jitter", "constant", "accel", "slew", "slew2"}));
  app.add_option("--duration", s.duration_s, "seconds")->check(CLI::Range(5.0, 86400.0));
  app.add_option("--seed", s.seed, "random seed");
  app.add_option("--max-rate", s.max_rate_deg_s, "deg/s: peak rate of slew/accel")->check(CLI::Range(0.0, 20.0));
  app.add_option("--slew-start", s.slew_start_s, "s");
  app.add_option("--boresight-angle", s.boresight_angle_deg, "deg between the boresights")->check(CLI::Range(1.0, 179.0));
  app.add_option("--tracker2-offset", s.tracker2_offset_s, "s, exposure offset of tracker 2")->check(CLI::Range(0.0, 0.99));
  app.add_option("--outlier-prob", s.outlier_probability, "per tracker sample, flagged valid")->check(CLI::Range(0.0, 1.0));
  app.add_option("--dropout-start", s.dropout_start_s, "s, both trackers invalid from");
  app.add_option("--dropout-length", s.dropout_length_s, "s");
  auto* dead2 = app.add_option("--tracker2-dead-after", s.tracker2_dead_after_s, "s, tracker 2 silent from")->check(CLI::Range(0.0, 86400.0));
  app.add_option("--tracker2-back-after", s.tracker2_back_after_s, "s, tracker 2 back from (with --tracker2-dead-after: an outage)")
      ->check(CLI::Range(0.0, 86400.0))
      ->needs(dead2);
  app.add_option("--gyro-step", steps, "T:SENSOR:ARCSEC_S offset step of a sensor (1..3)");
  std::string shift;
  app.add_option("--tracker2-shift", shift, "T:X:Y:Z tracker 2's mount turns by this rotation vector (its axes, arcsec) at T s");
  app.add_option("--scale-error", s.scale_error_rel, "1 sigma relative scale error vs ground");
  app.add_option("--offset-error", s.offset_error_arcsec_s, "1 sigma offset error vs ground, arcsec/s");
  app.add_option("--lambda-error", s.lambda_ground_error_arcsec, "1 sigma per axis of the ground Lambda's error, arcsec")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--misalignment", s.misalignment_arcsec, "1 sigma rate-sensor axis misalignment, arcsec")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--delay-jitter", s.tracker_delay_jitter_s, "s, tracker delivery delay varies by +- this")->check(CLI::Range(0.0, 0.1));
  app.add_option("--tracker-lf", s.tracker_lf_sigma_arcsec, "1 sigma slowly varying tracker error per axis, arcsec")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--tracker-loss", s.tracker_loss_probability, "per tracker result: lost")->check(CLI::Range(0.0, 1.0));
  app.add_option("--gyro-time-jitter", s.gyro_time_jitter_s, "s, rate samples taken up to +- this off their stamp")
      ->check(CLI::Range(0.0, 0.001));
  app.add_option("--missing-edges", s.gyro_missing_probability, "per rate-sensor edge: missing")->check(CLI::Range(0.0, 1.0));
  app.add_option("--gyro-gap", gaps, "START:LENGTH seconds without rate-sensor samples");
  app.add_option("--out", out_dir, "output directory")->required();
  CLI11_PARSE(app, argc, argv);
  if (s.tracker2_back_after_s >= 0.0 && !(s.tracker2_back_after_s > s.tracker2_dead_after_s)) {
    std::fprintf(stderr, "orientd-sim: --tracker2-back-after (%g s) must be after --tracker2-dead-after (%g s)\n",
                 s.tracker2_back_after_s, s.tracker2_dead_after_s);
    return 2;
  }
  for (const auto& st : steps) {
    double t = 0, a = 0;
    int sensor = 0;
    if (std::sscanf(st.c_str(), "%lf:%d:%lf", &t, &sensor, &a) != 3 || sensor < 1 || sensor > 3) {
      std::fprintf(stderr, "orientd-sim: --gyro-step '%s': expected T:SENSOR:ARCSEC_S with SENSOR 1..3\n", st.c_str());
      return 2;
    }
    s.gyro_steps.push_back({t, sensor - 1, a * kRadPerArcsec});
  }
  if (!shift.empty()) {
    double t = 0, x = 0, y = 0, z = 0;
    if (std::sscanf(shift.c_str(), "%lf:%lf:%lf:%lf", &t, &x, &y, &z) != 4 || !(t >= 0) || !std::isfinite(t) ||
        !(Vec3(x, y, z).norm() <= 3600.0)) {
      std::fprintf(stderr, "orientd-sim: --tracker2-shift '%s': expected T:X:Y:Z (T >= 0 s, the rotation at most 3600 arcsec)\n",
                   shift.c_str());
      return 2;
    }
    s.tracker2_shift_at_s = t;
    s.tracker2_shift_arcsec = Vec3(x, y, z);
  }
  for (const auto& g : gaps) {
    double t = 0, len = 0;
    if (std::sscanf(g.c_str(), "%lf:%lf", &t, &len) != 2 || !(len > 0) || !(t >= 0)) {
      std::fprintf(stderr, "orientd-sim: --gyro-gap '%s': expected START:LENGTH in seconds, LENGTH > 0\n", g.c_str());
      return 2;
    }
    s.gyro_gaps.push_back({t, len});
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "orientd-sim: cannot create %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const sim::ScenarioData d = sim::generate(s);
  auto open = [&](const char* name) {
    const std::string p = out_dir + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "w");
    if (!f) std::fprintf(stderr, "orientd-sim: cannot write %s\n", p.c_str());
    return f;
  };
  std::FILE* g = open("gyro.csv");
  std::FILE* t = open("trackers.csv");
  std::FILE* tr = open("truth.csv");
  std::FILE* c = open("config.toml");
  if (!g || !t || !tr || !c) return 1;
  io::write_gyro_header(g);
  for (const auto& x : d.gyro) io::write_gyro_row(g, x);
  io::write_trackers_header(t);
  for (const auto& x : d.trackers) io::write_trackers_row(t, x);
  io::write_truth_header(tr);
  for (const auto& x : d.truth) io::write_truth_row(tr, x);
  OrientdConfig cfg;  // the shipped defaults, whose feed rule the scenario used (truth on its grid)
  cfg.estimator = d.config;
  std::fputs(to_toml(cfg).c_str(), c);
  for (std::FILE* f : {g, t, tr, c}) std::fclose(f);
  sim::write_phases_csv(out_dir + "/phases.csv", d.phases);
  std::printf("orientd-sim: %s %.0f s seed %llu -> %s (%zu gyro, %zu tracker rows)\n", s.motion.c_str(), s.duration_s,
              static_cast<unsigned long long>(s.seed), out_dir.c_str(), d.gyro.size(), d.trackers.size());
  return 0;
}
