// What any linear predictor can do on `orbital_jitter`: the attitude and rate error floor at the
// output instants, per body axis, from the trackers' epochs (the rate sensors add almost nothing
// at these frequencies: --gyro shows it).
//
// The output at t_j is predicted h = 1–2 s past the newest tracker exposure (results arrive one
// period late; outputs at 10 Hz between epochs). The best linear prediction of a stationary
// Gaussian process from noisy samples is the Wiener (kriging) predictor; its mean squared error
// is a floor for every causal linear estimator with the same data, the joint and kalman kinds
// included. The simulated residual (sim/scenario.cpp) is, per axis, six sinusoids with random
// phases at log-uniform frequencies in [f_lo, f_hi]: over the ensemble its autocovariance is
// that of a process with flat power per log-frequency in the band and none outside it, which is
// what the predictor here is designed for. A real control residual rolls off smoothly above
// the controller's bandwidth instead; --rolloff N puts power ∝ (f/f_hi)^-N per log-frequency
// above f_hi (same RMS), and --design-hi lets the predictor assume another edge than the truth
// has, to show what knowing the edge is worth.
//
// Measurement model, from the simulator's defaults: each tracker's white noise (per its axes,
// boresight worst) and its slowly varying error (per axis, periods of minutes), fused per body
// axis with the white noise's weights; a constant and a linear trend of unknown size (the orbit's
// pointing and rate) that the predictor must not be biased by.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "pipeline/quat.hpp"
#include "sim/scenario.hpp"

using namespace orientd;

namespace {

// Flat power per log-frequency over [lo, hi] (and ∝ (f/hi)^-rolloff above hi when rolloff > 0),
// total variance rms², as a table of (angular frequency, variance) on a log grid.
struct Spectrum {
  std::vector<double> w_rad_s, var;
  Spectrum(double lo, double hi, double rms, double rolloff) {
    constexpr int kPoints = 3000;
    const double top = rolloff > 0.0 ? 40.0 * hi : hi;
    const double l0 = std::log(lo), l1 = std::log(top);
    double total = 0.0;
    for (int i = 0; i < kPoints; ++i) {
      const double f = std::exp(l0 + (i + 0.5) * (l1 - l0) / kPoints);
      const double p = f <= hi ? 1.0 : std::pow(f / hi, -rolloff);
      w_rad_s.push_back(2.0 * kPi * f);
      var.push_back(p);
      total += p;
    }
    for (double& v : var) v *= rms * rms / total;
  }
  // Cov(x(t + τ), x(t)) and its derivatives in τ (order 0, 1, 2).
  double cov(double tau, int order) const {
    double s = 0.0;
    for (std::size_t i = 0; i < var.size(); ++i) {
      const double w = w_rad_s[i];
      s += order == 0 ? var[i] * std::cos(w * tau) : order == 1 ? -var[i] * w * std::sin(w * tau) : var[i] * w * w * std::cos(w * tau);
    }
    return s;
  }
};

struct Axis {
  double white_arcsec = 0.0;  // fused 1σ of one epoch
  double lf_arcsec = 0.0;     // fused 1σ of the slow error
};

// Per body axis: the white noise fused from both trackers (their covariances rotated into the
// body frame, information added), and the slow error through the same weights.
std::array<Axis, 3> fused_axes(const sim::ScenarioSpec& s) {
  const Mat3 r1 = s.tracker_sigma_arcsec.cwiseProduct(s.tracker_sigma_arcsec).asDiagonal();
  const Mat3 rot = exp_rotvec(Vec3::UnitX() * (s.boresight_angle_deg * kRadPerDeg)).toRotationMatrix();
  const Mat3 r2 = rot * r1 * rot.transpose();
  const Mat3 p = (r1.inverse() + r2.inverse()).inverse();
  const Mat3 w1 = p * r1.inverse(), w2 = p * r2.inverse();
  const Mat3 lf = s.tracker_lf_sigma_arcsec * s.tracker_lf_sigma_arcsec * (w1 * w1.transpose() + w2 * w2.transpose());
  std::array<Axis, 3> a{};
  for (int i = 0; i < 3; ++i) a[i] = {std::sqrt(p(i, i)), std::sqrt(lf(i, i))};
  return a;
}

struct Floor {
  double attitude_arcsec, rate_arcsec_s;
};

// Design the predictor for `design`, evaluate it under `truth`. Epochs at 0, −1, …, −(n−1) s;
// targets x(h) and ẋ(h) for h over the horizon grid; the slow error a band of periods 60–600 s.
Floor floor_for(const Spectrum& design, const Spectrum& truth, const Axis& ax, const std::vector<double>& horizons_s, int n_epochs,
                double gyro_1s_arcsec_s) {
  const Spectrum lf(1.0 / 600.0, 1.0 / 60.0, ax.lf_arcsec, 0.0);
  // A constant and a trend of unknown size: a large prior on both, so the weights sum to one and
  // carry no bias from the orbit's pointing or rate (kriging with a linear mean).
  constexpr double kBig = 1e6;
  const int g = gyro_1s_arcsec_s > 0.0 ? n_epochs : 0;  // 1 s gyro means ending at h, h − 1, …
  const int n = n_epochs + g;
  double mse_a = 0.0, mse_r = 0.0;
  for (double h : horizons_s) {
    // Observation i: an epoch at t_i = −i, or a gyro mean over [e − 1, e], e = h − (i − n_epochs).
    auto cov = [&](const Spectrum& sp, bool with_noise, Eigen::MatrixXd& c, Eigen::VectorXd& ca, Eigen::VectorXd& cr) {
      c.resize(n, n);
      ca.resize(n);
      cr.resize(n);
      auto epoch_t = [](int i) { return -static_cast<double>(i); };
      auto gyro_end = [&](int i) { return h - static_cast<double>(i - n_epochs); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          double v;
          if (i < n_epochs && j < n_epochs) {
            const double ti = epoch_t(i), tj = epoch_t(j);
            v = sp.cov(ti - tj, 0) + (with_noise ? lf.cov(ti - tj, 0) + (i == j ? ax.white_arcsec * ax.white_arcsec : 0.0) : 0.0);
            v += with_noise ? 0.0 : kBig * (1.0 + ti * tj);
          } else if (i < n_epochs || j < n_epochs) {
            const int e = i < n_epochs ? i : j, b = i < n_epochs ? j : i;
            const double te = epoch_t(e), end = gyro_end(b);
            v = sp.cov(end - te, 0) - sp.cov(end - 1.0 - te, 0) + (with_noise ? 0.0 : kBig * te);
          } else {
            const double ea = gyro_end(i), eb = gyro_end(j);
            v = sp.cov(ea - eb, 0) - sp.cov(ea - eb + 1.0, 0) - sp.cov(ea - eb - 1.0, 0) + sp.cov(ea - eb, 0);
            v += with_noise ? (i == j ? gyro_1s_arcsec_s * gyro_1s_arcsec_s : 0.0) : kBig;
          }
          c(i, j) = v;
        }
      for (int i = 0; i < n; ++i) {
        if (i < n_epochs) {
          const double ti = epoch_t(i);
          ca(i) = sp.cov(h - ti, 0) + (with_noise ? 0.0 : kBig * (1.0 + h * ti));
          cr(i) = sp.cov(h - ti, 1) + (with_noise ? 0.0 : kBig * ti);
        } else {
          const double e = gyro_end(i);
          ca(i) = sp.cov(h - e, 0) - sp.cov(h - e + 1.0, 0) + (with_noise ? 0.0 : kBig * h);
          cr(i) = sp.cov(h - e, 1) - sp.cov(h - e + 1.0, 1) + (with_noise ? 0.0 : kBig);
        }
      }
    };
    // Design: the assumed signal, the noise, the unknown mean (with_noise = false adds the mean's
    // prior and drops the noise, so the two calls are summed).
    Eigen::MatrixXd cd, cm, ct;
    Eigen::VectorXd dad, drd, dam, drm, tat, trt;
    cov(design, true, cd, dad, drd);
    cov(Spectrum(1.0, 1.0, 0.0, 0.0), false, cm, dam, drm);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(cd + cm);
    const Eigen::VectorXd wa = ldlt.solve(dad + dam), wr = ldlt.solve(drd + drm);
    // Truth: MSE = Var(target) − 2 wᵀc + wᵀ C w (the mean cancels: the weights are unbiased).
    cov(truth, true, ct, tat, trt);
    mse_a += truth.cov(0.0, 0) - 2.0 * wa.dot(tat) + wa.dot(ct * wa);
    mse_r += truth.cov(0.0, 2) - 2.0 * wr.dot(trt) + wr.dot(ct * wr);
  }
  const double k = static_cast<double>(horizons_s.size());
  return {std::sqrt(mse_a / k), std::sqrt(mse_r / k)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the attitude and rate floor of any linear predictor on orbital_jitter"};
  sim::ScenarioSpec s;
  double rolloff = 0.0, design_hi = 0.0, gyro = 0.0;
  int epochs = 60;
  app.add_option("--rolloff", rolloff, "truth: power per log-frequency falls as (f/f_hi)^-N above the band (0: none, as simulated)");
  app.add_option("--design-hi", design_hi, "the predictor assumes this upper edge, Hz (default: the truth's)");
  app.add_option("--gyro", gyro, "also use 1 s rate-sensor means with this white 1 sigma, arcsec/s (Table 1: 11.6)");
  app.add_option("--epochs", epochs, "tracker epochs the predictor uses")->check(CLI::Range(4, 400));
  app.add_option("--tracker-lf", s.tracker_lf_sigma_arcsec, "1 sigma of each tracker's slow error, arcsec");
  app.add_option("--residual", s.control_residual_arcsec, "RMS of the control residual per axis, arcsec");
  CLI11_PARSE(app, argc, argv);
  // Outputs every period, h from the delivery delay plus the feed rule's cutoff to one tracker
  // period more (one epoch a second).
  std::vector<double> horizons;
  const double period_s = s.feed.period.to_seconds();
  for (double h = s.tracker_delay_s + s.feed.cutoff.to_seconds() + 0.5 * period_s; h < s.tracker_delay_s + 1.0; h += period_s)
    horizons.push_back(h);
  const Spectrum truth(sim::kControlResidualLowHz, sim::kControlResidualHighHz, s.control_residual_arcsec, rolloff);
  const Spectrum design(sim::kControlResidualLowHz, design_hi > 0.0 ? design_hi : sim::kControlResidualHighHz,
                        s.control_residual_arcsec, design_hi > 0.0 ? 0.0 : rolloff);
  const auto axes = fused_axes(s);
  std::printf("residual %.1f″ RMS, band %.3f–%.3f Hz%s; predictor assumes edge %.3f Hz; %d epochs; horizon %.3f–%.3f s\n",
              s.control_residual_arcsec, sim::kControlResidualLowHz, sim::kControlResidualHighHz,
              rolloff > 0 ? " with a roll-off above" : " (as simulated)", design_hi > 0 ? design_hi : sim::kControlResidualHighHz,
              epochs, horizons.front(), horizons.back());
  std::printf("axis  epoch 1σ ″  slow 1σ ″   attitude floor ″   rate floor ″/s\n");
  const char* names = "XYZ";
  for (int i = 0; i < 3; ++i) {
    const Floor f = floor_for(design, truth, axes[i], horizons, epochs, gyro);
    std::printf("%c     %9.2f  %9.2f   %16.2f   %14.2f\n", names[i], axes[i].white_arcsec, axes[i].lf_arcsec, f.attitude_arcsec,
                f.rate_arcsec_s);
  }
}
