// What any linear predictor can do on `orbital_jitter`: the attitude and rate error floor at the
// output instants, per body axis, from the trackers' epochs (sim/prediction_floor.hpp; the rate
// sensors add almost nothing at these frequencies: --gyro shows it), with the simulator's
// defaults for the trackers and the feed rule.
//
// A real control residual rolls off smoothly above the controller's bandwidth, unlike the
// simulated band's sharp edge: --rolloff N puts power ∝ (f/f_hi)^-N per log-frequency above f_hi
// (same RMS), and --design-hi / --design-rolloff let the predictor assume another spectrum than
// the truth has, to show what knowing it is worth and which assumption is safe when it is not
// known. --line N also prints what a least-squares line through the newest N epochs does under
// the same truth (the joint kind's predictor fits such lines).
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "sim/prediction_floor.hpp"

using namespace orientd;

int main(int argc, char** argv) {
  CLI::App app{"the attitude and rate floor of any linear predictor on orbital_jitter"};
  sim::ScenarioSpec s;
  double rolloff = 0.0, design_hi = 0.0, gyro = 0.0;
  std::optional<double> design_rolloff;
  std::vector<int> lines;
  int epochs = 60, seeds = 0;
  app.add_option("--rolloff", rolloff, "truth: power per log-frequency falls as (f/f_hi)^-N above the band (0: none, as simulated)");
  app.add_option("--design-hi", design_hi, "the predictor assumes this upper edge, Hz (default: the truth's)");
  app.add_option("--design-rolloff", design_rolloff, "the predictor assumes this roll-off above its edge (default: the truth's)")
      ->check(CLI::Range(0.0, 20.0));
  app.add_option("--line", lines, "also the error of a least-squares line through the newest N epochs (repeatable)")
      ->check(CLI::Range(2, 400));
  app.add_option("--gyro", gyro, "also use 1 s rate-sensor means with this white 1 sigma, arcsec/s (Table 1: 11.6)");
  app.add_option("--epochs", epochs, "tracker epochs the predictor uses")->check(CLI::Range(4, 400));
  app.add_option("--tracker-lf", s.tracker_lf_sigma_arcsec, "1 sigma of each tracker's slow error, arcsec");
  app.add_option("--residual", s.control_residual_arcsec, "RMS of the control residual per axis, arcsec");
  app.add_option("--seeds", seeds,
                 "also print the residual's rate RMS per axis that orbital_jitter seeds 1..N drew in 30 min (≈2 s per seed)")
      ->check(CLI::Range(0, 20));
  CLI11_PARSE(app, argc, argv);
  // Outputs every period, h from the delivery delay plus the feed rule's cutoff to one tracker
  // period more (one epoch a second).
  std::vector<double> horizons;
  const double period_s = s.feed.period.to_seconds();
  for (double h = s.tracker_delay_s + s.feed.cutoff.to_seconds() + 0.5 * period_s; h < s.tracker_delay_s + 1.0; h += period_s)
    horizons.push_back(h);
  const sim::ResidualSpectrum truth(sim::kControlResidualLowHz, sim::kControlResidualHighHz, s.control_residual_arcsec, rolloff);
  const double design_edge = design_hi > 0.0 ? design_hi : sim::kControlResidualHighHz;
  const double design_roll = design_rolloff.value_or(rolloff);
  const sim::ResidualSpectrum design(sim::kControlResidualLowHz, design_edge, s.control_residual_arcsec, design_roll);
  const auto axes = sim::fused_floor_axes(s);
  std::printf("residual %.1f″ RMS, band %.3f–%.3f Hz, roll-off %g above (0: as simulated); predictor assumes edge %.3f Hz, "
              "roll-off %g; %d epochs; horizon %.3f–%.3f s\n",
              s.control_residual_arcsec, sim::kControlResidualLowHz, sim::kControlResidualHighHz, rolloff, design_edge, design_roll,
              epochs, horizons.front(), horizons.back());
  std::printf("axis  epoch 1σ ″  slow 1σ ″   attitude floor ″   rate floor ″/s\n");
  const char* names = "XYZ";
  for (int i = 0; i < 3; ++i) {
    const sim::Floor f = sim::prediction_floor(design, truth, axes[i], horizons, epochs, gyro);
    std::printf("%c     %9.2f  %9.2f   %16.2f   %14.2f\n", names[i], axes[i].white_arcsec, axes[i].lf_arcsec, f.attitude_arcsec,
                f.rate_arcsec_s);
  }
  for (int n : lines) {
    std::array<sim::Floor, 3> f{};
    for (int i = 0; i < 3; ++i) f[i] = sim::line_fit_error(truth, axes[i], horizons, n);
    std::printf("line through the newest %d epochs: attitude %.2f / %.2f / %.2f ″, rate %.2f / %.2f / %.2f ″/s\n", n,
                f[0].attitude_arcsec, f[1].attitude_arcsec, f[2].attitude_arcsec, f[0].rate_arcsec_s, f[1].rate_arcsec_s,
                f[2].rate_arcsec_s);
  }
  if (seeds > 0) {
    const Vec3 r = sim::realised_residual_rate_rms(seeds, 1800.0, s.control_residual_arcsec);
    std::printf("residual rate RMS drawn by seeds 1–%d (30 min, pooled): %.2f / %.2f / %.2f ″/s; the ensemble's %.2f ″/s\n", seeds,
                r.x(), r.y(), r.z(), std::sqrt(truth.cov(0.0, 2)));
  }
}
