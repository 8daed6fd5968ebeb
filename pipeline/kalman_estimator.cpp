#include "pipeline/kalman_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/input_checks.hpp"
#include "pipeline/residual_model.hpp"

namespace orientd {
namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

Vec3 diag_sqrt(const Mat3& m) { return m.diagonal().cwiseMax(0.0).cwiseSqrt(); }

constexpr int kOnsetBlocks = 4;        // 0.2 s of 50 ms blocks
constexpr double kOnsetChi2 = 16.0;      // 3 dof
constexpr double kOnsetLongChi2 = 8.0;     // ... and their 1 s mean beyond this
constexpr double kOnsetLong_s = 1.0;
constexpr int kAdaptFirstResults = 30;  // adapt(): the shortest mean from a start
// A manoeuvre start is undone once the quiet model has predicted this many tracker results
// exposed at least kFalseStartSettle after it (and every result before them).
constexpr int kFalseStartResults = 2;
constexpr Duration kFalseStartSettle = Duration::from_ms(500);
// The smallest share of a manoeuvre's jerk PSD an axis gets, relative to the axis along its
// departure (enter_manoeuvre): 0.05, a jerk of 1.8 ″/s³/√Hz off that axis. Slews, 12 seeds,
// attitude about X / Y (off the slew axis): 6.2 / 7.4″ at 1.5 °/s and 6.8 / 8.1″ at 2 °/s, against
// 7.9 / 8.7″ and 8.3 / 9.0″ with every axis given the whole PSD; 0.02 is within 0.2″ of 0.05.
constexpr double kJerkShareFloor = 0.05;
// The two motion models' log-likelihood ratio per axis (a leaky sum over about
// kModelMemoryResults tracker results) must pass this, in nats, for the output filter to change
// model on that axis.
constexpr double kModelSwitchNats = 2.0;
constexpr double kModelMemoryResults = 1000.0;
// learn_rate_noise(): the running mean holds the terms of up to 1000 s (one a block: about
// 17 min) and moves the model from 20 s of them on, once it is beyond 1 at 3σ of its own
// spread, towards the mean plus 2σ, by at most 2 % a second; each term capped at 9 times the
// mean so far (χ²(1) at 3σ: the mean of a right model then comes out 0.5 % low); at most 5×
// the configured noise.
constexpr int kRateNoiseTerms_s = 1000;
constexpr int kRateNoiseMinTerms_s = 20;
// The mean of N s of overlapping terms (one a block, each over three 1 s means) spreads as
// √(2·0.78/N): the integral of the squared autocorrelation of the second difference's (1, −2, 1)
// kernel, in seconds, for white noise. Non-overlapping terms, one a second, gave √(2·1.94/N): the
// overlapping ones learn 2.5 times faster from the same data.
constexpr double kRateNoiseTermCorrelation_s = 0.78;
constexpr double kRateNoiseSigmas = 3.0;
constexpr double kRateNoiseMargin = 2.0;
constexpr double kRateNoiseCap = 9.0;
constexpr double kRateNoiseMaxScale2 = 25.0;
constexpr double kRateNoiseStep_s = 1.02;  // the most the scale moves in a second

}  // namespace

KalmanEstimator::KalmanEstimator(const EstimatorConfig& cfg)
    : cfg_(cfg), kcfg_(cfg.kalman), triad_(cfg.gyro), ground_(triad_.ground()), lambda_(cfg.fusion, cfg.tracker.slow_sigma_rad) {
  const double block_s = kcfg_.block.to_seconds();
  min_block_samples_ = std::max(1, static_cast<int>(std::ceil(0.5 * block_s * cfg.gyro.nominal_rate_hz)));
  detector_blocks_ = std::clamp(static_cast<int>(std::lround(kcfg_.detector_window.to_seconds() / block_s)), 2, 64);
  onset_long_blocks_ = std::clamp(static_cast<int>(std::lround(kOnsetLong_s / block_s)), 2, 64);
  rate_noise_step_ = std::pow(kRateNoiseStep_s, 1.0 / onset_long_blocks_);
  const auto capacity = static_cast<std::size_t>(std::ceil((kcfg_.horizon.to_seconds() + 2.0) / block_s)) + 8;
  blocks_.resize(capacity);
  pending_.reserve(64);
  std::array<Vec3, 3> axes{triad_.axis(0), triad_.axis(1), triad_.axis(2)};
  Mat3 sensor_from_ref;
  for (int i = 0; i < 3; ++i) sensor_from_ref.row(i) = axes[i].transpose();
  ref_from_sensor_rates_ = sensor_from_ref.inverse();  // the triad is checked non-degenerate at config load
  for (KalmanFilter* f : {&horizon_.f, &pass_.f, &companion_.f}) {
    f->set_axes(axes);
    f->set_scale_min_rate(cfg.calibration.scale_min_rate_rad_s);
  }
  const int terms = std::clamp(kcfg_.residual_terms, 0, kKfResidualTerms);
  std::array<double, kKfResidualTerms> f0{}, sigma{};
  residual_terms(cfg.predictor.residual_rms_rad, cfg.predictor.residual_band_hz, terms, f0.data(), sigma.data());
  for (int k = 0; k < terms; ++k) residual_model_[k] = KalmanResidualTerm{f0[k], sigma[k]};
  companion_.f.set_residual(residual_model_);
  companion_on_ = companion_.f.has_residual();
}

// ---------------------------------------------------------------------------------------------
// Rate sensors: validated, converted with the ground k and b (the filter estimates the rest),
// summed into blocks on the grid (k·block, (k+1)·block].

void KalmanEstimator::on_gyro(const GyroSample& s) {
  const GyroCheck check = gyro_acceptable(s, last_gyro_t_, triad_, cfg_.gyro, counters_);
  if (check.kind == GyroCheckKind::kRefused) return;
  // Missed edges: the blocks over the gap hold fewer samples or none; the motion model carries
  // the state across, and no sample is invented. The block the gap ends in counts the samples
  // lost (block_variance).
  if (check.kind == GyroCheckKind::kAfterGap) last_gap_end_ = s.t;
  const std::int64_t block_ns = kcfg_.block.ns();
  const std::int64_t index = floor_div(s.t.ns() - 1, block_ns);
  if (cur_n_ > 0 && index != cur_index_) close_block();
  cur_index_ = index;
  cur_lost_ += check.lost_samples;
  for (int i = 0; i < 3; ++i) cur_sum_[i] += (s.u[i] - ground_.offset[i]) / ground_.scale_per_rad_s[i];
  cur_t_sum_s_ += (s.t - Timestamp::from_ns(index * block_ns)).to_seconds();
  ++cur_n_;
  last_gyro_t_ = s.t;
  ++counters_.gyro_accepted;
}

void KalmanEstimator::close_block() {
  const std::int64_t block_ns = kcfg_.block.ns();
  Block b;
  b.t_end = Timestamp::from_ns((cur_index_ + 1) * block_ns);
  b.n = cur_n_;
  b.lost = cur_lost_;
  b.mean_rad_s = cur_sum_ / cur_n_;
  b.lag_s = kcfg_.block.to_seconds() - cur_t_sum_s_ / cur_n_;
  cur_sum_.setZero();
  cur_n_ = 0;
  cur_lost_ = 0;
  cur_t_sum_s_ = 0;
  push_block(b);
}

void KalmanEstimator::push_block(const Block& b) {
  if (b.n < min_block_samples_) {
    // The edge of a gap: a mean of a few samples carries their full noise (one sample: ≈ 0.8 °/s,
    // against the 250 ″/s the 1 s-scale model would give it) and is better left out.
    ++counters_.kalman_gyro_short;
    return;
  }
  if (started_ && b.t_end <= horizon_.t) {
    ++counters_.kalman_gyro_late;
    return;
  }
  if (blocks_size_ == blocks_.size()) advance_horizon(blocks_[blocks_head_].t_end);  // outputs stopped
  blocks_[(blocks_head_ + blocks_size_) % blocks_.size()] = b;
  ++blocks_size_;
}

// ---------------------------------------------------------------------------------------------
// Trackers: validated, paired for Λ, then queued for the horizon in exposure order.

void KalmanEstimator::on_tracker(const TrackerSample& s_in) {
  ++counters_.tracker_received;
  if (!tracker_acceptable(s_in, cfg_.limits, last_valid_, counters_)) return;
  TrackerSample s = s_in;
  s.q_inertial_from_st.normalize();
  const int idx = s.tracker - 1;
  last_valid_[idx] = s;
  if (const auto& other = last_valid_[1 - idx]; other && (other->t_exposure - s.t_exposure).abs() <= cfg_.fusion.pair_tolerance) {
    if (idx == 0) add_lambda_pair(s.q_inertial_from_st, other->q_inertial_from_st, 0.0);
    else add_lambda_pair(other->q_inertial_from_st, s.q_inertial_from_st, 0.0);
  }
  if (started_ && s.t_exposure < horizon_.t) {
    ++counters_.kalman_tracker_late;
    return;
  }
  if (pending_.size() == pending_.capacity()) advance_horizon(pending_.front().t_exposure);
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), s,
                                   [](const TrackerSample& a, const TrackerSample& b) { return a.t_exposure < b.t_exposure; });
  pending_.insert(at, s);
}

// A Λ sample from two results at one exposure time (simultaneous, or one carried by the filter):
// its 1σ per st1 axis is tracker 1's, tracker 2's seen in st1 axes and the carrying's (isotropic).
void KalmanEstimator::add_lambda_pair(const Quat& q1, const Quat& q2, double extra_rad) {
  const Vec3 sigma = cfg_.tracker.sigma_rad * (1.0 + cfg_.tracker.sigma_growth_per_deg_s * horizon_.f.rate().norm() / kRadPerDeg);
  const Vec3 sample_sigma = lambda_.sample_sigma(sigma, extra_rad * extra_rad);
  if (extra_rad > 0.0) ++counters_.pairs_propagated; else ++counters_.pairs_simultaneous;
  // A carried pair shares each result with the pair before or after it (propagated_pair()).
  const double shared = extra_rad > 0.0 ? 2.0 : 1.0;
  switch (lambda_.add_pair(q1, q2, cfg_.fusion.pair_gate_sigma * sample_sigma.norm(), sample_sigma, shared)) {
    case LambdaEstimator::Result::kGated: ++counters_.lambda_samples_rejected; break;
    case LambdaEstimator::Result::kUpdated: ++counters_.lambda_updates; break;
    case LambdaEstimator::Result::kUpdateRejected: ++counters_.lambda_rejected; break;
    case LambdaEstimator::Result::kStep: ++counters_.lambda_steps; break;
    case LambdaEstimator::Result::kUsed: break;
  }
}

// ---------------------------------------------------------------------------------------------
// Models

KalmanProcessNoise KalmanEstimator::noise(const Detector& d) const {
  KalmanProcessNoise n;
  if (d.manoeuvre) {
    // With the rate sensors' noise raised over the configured model (learn_rate_noise()), the
    // jerk's PSD is raised alike, so the manoeuvre model keeps the bandwidth it was tuned for: a
    // slew's ramps are steps of acceleration the jerk noise only stands for, and a lower gain
    // lags them (sensors 1.5× the model, slew to 2 °/s, 5 seeds, against a build without it:
    // Z 19.99 → 16.28″, rate Z 30.1 → 26.3 ″/s; quiet flight does not use it).
    n.jerk_psd = kcfg_.jerk_manoeuvre_rad_s3_sqrt_hz * kcfg_.jerk_manoeuvre_rad_s3_sqrt_hz * rate_noise_.scale2.mean() *
                 d.jerk_share;
  } else {
    n.jerk_psd = 2.0 * d.accel_sigma_rad_s2.cwiseAbs2() / kcfg_.accel_tau_s;
    n.accel_tau_s = kcfg_.accel_tau_s;
  }
  n.accel_psd = kcfg_.accel_noise_rad_s2_sqrt_hz * kcfg_.accel_noise_rad_s2_sqrt_hz;
  n.bias_psd = kcfg_.bias_walk_rad_s_sqrt_s * kcfg_.bias_walk_rad_s_sqrt_s;
  n.gm_sigma_rad_s = kcfg_.gm_sigma_rad_s;
  n.gm_tau_s = kcfg_.gm_tau_s;
  return n;
}

// The mean of n samples is white at the 1 s scale: σ1s²·(1 s)/(n / f). Shorter means are
// noisier than that (the noise is anti-persistent), but consecutive ones cancel, and what the
// outputs need is the angle over about a second.
//
// A lost sample breaks that cancellation: its share of the noise (one sample's variance,
// kalman.rate_noise_sample_arcsec_s², about (1 °/s)²) is missing from the sum for good, so each
// adds that variance over n² to the block's mean. Without the term, 1 % of samples lost (orbital,
// seed 1, 300 s) took the attitude from 1.45 / 1.68 / 5.67″ to 11.8 / 12.7 / 13.7″: the filter
// followed blocks 80 ″/s off as if good to 42 ″/s.
Vec3 KalmanEstimator::block_variance(int n, std::uint64_t lost) const {
  const double span_s = static_cast<double>(n) / cfg_.gyro.nominal_rate_hz;
  const double nd = static_cast<double>(n);
  const double sample2 = kcfg_.rate_noise_sample_rad_s * kcfg_.rate_noise_sample_rad_s;
  return rate_noise_.scale2 *
         (kcfg_.rate_noise_1s_rad_s * kcfg_.rate_noise_1s_rad_s / span_s + static_cast<double>(lost) * sample2 / (nd * nd));
}

// The configured noise model is a datasheet's or a ground test's; a sensor in flight can be
// noisier (another unit, temperature, ageing). Told the noise is smaller than it is, the filter
// follows the noise and its detector takes the noise for manoeuvres: with the sensors' noise 1.5
// times the model, orbital flight went from 1.30 / 1.55 / 2.75″ to 17.5 / 17.2 / 12.2″, with 434
// manoeuvre starts in 30 min (compare_estimators --gyro-noise-scale 1.5, seed 1). So the noise is
// measured in flight, from the sensors alone: the Hadamard variance at 1 s, the mean square of
// the second difference of consecutive 1 s means over 6 (IEEE Std 952's statistic for rate
// sensors; white noise at 1 s gives the variance of a 1 s mean, and a constant or linearly
// changing rate gives nothing, so offsets, their drift, orbital motion and a slew at constant
// acceleration do not count). 1 s is the scale the model is fitted at (shorter means are
// anti-persistent: block_variance). The reference is Table 1's 1 s figure for the configured
// σ(lsq), not kalman.rate_noise_1s (a white fit chosen for the filter: against it the statistic
// reads 1.5 on sensors as configured). Its running mean scales the block variance once it says,
// at 3σ of its own spread, that the sensor is noisier than configured: a right model stays as
// configured (measured 0.96-1.01 of it on the simulated sensors). A term is taken at every block,
// from the three seconds ending there (overlapping terms: 2.5 times the information of one term
// a second). A lost sample starts the three seconds again. Each term is capped at 9 times the mean so far: a slew's changes of acceleration
// make second differences of hundreds of ″/s, and count as no more. It only ever raises the
// noise over the configured figure: a quieter sensor is not a danger. It reads the sensors
// alone, not the filters' innovations, so a model far off cannot keep itself off (a detector in
// a manoeuvre on noise most of the time does not stop it).
void KalmanEstimator::learn_rate_noise(const Block& b) {
  RateNoise& r = rate_noise_;
  // Counted on every block, before the ring's early returns: for 3 s after each lost sample the
  // ring refills, and the scale it set still applies (counted only at full rings, orbital flight
  // lost about 150 of its 1800 s: 1.5×, seed 1, 1593 → 1745).
  if (r.scale2.maxCoeff() > 1.0 && ++r.raised_blocks % onset_long_blocks_ == 0) ++counters_.kalman_rate_noise_raised;
  const bool contiguous = r.last_t_end && b.t_end - *r.last_t_end == kcfg_.block;
  r.last_t_end = b.t_end;
  if (b.lost > 0 || !contiguous) {
    // Start again: a lost sample breaks the noise's cancellation (block_variance), a missing
    // block the grid.
    r.win_sum.fill(Vec3::Zero());
    r.win_n.fill(0);
    r.filled = 0;
    if (b.lost > 0) return;
  }
  // The block joins the newest second; the block a second older moves to the second before, and
  // so on: three consecutive 1 s sums, ending at this block.
  const int w = onset_long_blocks_;
  const int cap = 3 * w + 1;
  auto at = [&](int back) { return (r.head + cap - back) % cap; };
  r.block_sum[r.head] = b.mean_rad_s * b.n;
  r.block_n[r.head] = b.n;
  r.head = (r.head + 1) % cap;
  ++r.filled;
  r.win_sum[0] += b.mean_rad_s * b.n;
  r.win_n[0] += b.n;
  for (int k = 1; k <= 3; ++k) {
    if (r.filled <= k * w) break;
    const int i = at(k * w + 1);
    r.win_sum[k - 1] -= r.block_sum[i];
    r.win_n[k - 1] -= r.block_n[i];
    if (k < 3) {
      r.win_sum[k] += r.block_sum[i];
      r.win_n[k] += r.block_n[i];
    }
  }
  if (r.filled < 3 * w) return;
  Vec3 mean[3];
  double var_unit[3];  // each second's variance per unit of the model's 1 s variance
  for (int k = 0; k < 3; ++k) {
    mean[k] = r.win_sum[k] / r.win_n[k];
    var_unit[k] = cfg_.gyro.nominal_rate_hz / r.win_n[k];  // (1 s) / span
  }
  const Vec3 d2 = mean[0] - 2.0 * mean[1] + mean[2];
  const double sigma_1s = cfg_.gyro.filter.lsq_sigma_rad_s * kMeanOverLsqAt1s;
  const double var_d2 = (var_unit[0] + 4.0 * var_unit[1] + var_unit[2]) * sigma_1s * sigma_1s;
  r.terms = std::min(r.terms + 1, kRateNoiseTerms_s * w);
  for (int i = 0; i < 3; ++i) {
    const double z = std::min(d2[i] * d2[i] / var_d2, kRateNoiseCap * r.ratio[i]);
    r.ratio[i] += (z - r.ratio[i]) / r.terms;
    // Moved by at most 2 % a second: a jump (on one sensor, or early, on a mean of a few dozen
    // terms) threw the output filter off the trackers for 10-15 s at a time in the first minutes
    // of orbital_jitter (1.5× noise, seed 1: 13.4 / 31.7 / 7.7″).
    r.scale2[i] *= std::clamp(rate_noise_target(i) / r.scale2[i], 1.0 / rate_noise_step_, rate_noise_step_);
  }
}

// Towards the mean plus 2σ of its spread once the mean says at 3σ that the sensor is noisier
// than configured, else the configured model: told a little more noise than there is, the filter
// loses nothing measurable (sensors 1.2× the model: orbital flight the same to 0.01″ told 1.44 or
// 1.6 times the variance, a test build holding the scale fixed), told a little less, its detector
// starts on noise (one term a second took in 0.92-0.98 of it, and the detector started on noise
// 9 times in the 5 × 23 min after, against 2 as configured).
double KalmanEstimator::rate_noise_target(int i) const {
  const RateNoise& r = rate_noise_;
  const double terms_s = static_cast<double>(r.terms) / onset_long_blocks_;
  if (terms_s < kRateNoiseMinTerms_s) return 1.0;
  const double spread = std::sqrt(2.0 * kRateNoiseTermCorrelation_s / terms_s);
  const double ratio = std::min(r.ratio[i], kRateNoiseMaxScale2);
  if (ratio * (1.0 - kRateNoiseSigmas * spread) <= 1.0) return 1.0;
  return std::min(ratio * (1.0 + kRateNoiseMargin * spread), kRateNoiseMaxScale2);
}

// A measurement carried over from an earlier run (the daemon's state file): its mean and the
// seconds behind it (at most the running mean's 1000 s), as if this run had measured them. Before
// the start the model takes it at once, so the first minutes fly on the noise as it is; in flight
// it is approached at 2 % a second like a measurement of this run's.
void KalmanEstimator::restore_rate_noise(const RateNoiseState& s) {
  RateNoise& r = rate_noise_;
  const double blocks = std::min(s.measured_s, static_cast<double>(kRateNoiseTerms_s)) * onset_long_blocks_;
  r.terms = static_cast<int>(std::lround(blocks));
  for (int i = 0; i < 3; ++i) r.ratio[i] = s.variance_ratio[i];
  if (!started_)
    for (int i = 0; i < 3; ++i) r.scale2[i] = rate_noise_target(i);
}

Mat3 KalmanEstimator::tracker_covariance(int tracker, const Vec3& omega_ref) const {
  const double growth = 1.0 + cfg_.tracker.sigma_growth_per_deg_s * omega_ref.norm() / kRadPerDeg;
  Mat3 r = (cfg_.tracker.sigma_rad * growth).cwiseAbs2().asDiagonal();
  if (tracker == 2) {
    // Λ's own uncertainty (st1 axes) seen in tracker 2's axes.
    const Mat3 st2_from_st1 = lambda_.lambda().toRotationMatrix();
    r += st2_from_st1 * Mat3(lambda_.sigma_st1_rad().cwiseAbs2().asDiagonal()) * st2_from_st1.transpose();
  }
  return r;
}

double KalmanEstimator::Detector::statistic() const {
  if (size == 0) return 0.0;
  const double n = size;
  const Vec3 mean = sum_nu / n;
  const Vec3 var_mean = sum_s / (n * n);
  return (mean.cwiseAbs2().cwiseQuotient(var_mean)).sum();
}

Vec3 KalmanEstimator::Detector::recent_mean(int n, double& chi2) const {
  const int cap = static_cast<int>(nu.size());
  n = std::min(n, filled);
  chi2 = 0.0;
  if (n <= 0) return Vec3::Zero();
  Vec3 sum_nu_n = Vec3::Zero(), sum_s_n = Vec3::Zero();
  for (int k = 1; k <= n; ++k) {
    const int i = (head + cap - k) % cap;
    sum_nu_n += nu[i];
    sum_s_n += s[i];
  }
  const Vec3 mean = sum_nu_n / n;
  chi2 = mean.cwiseAbs2().cwiseQuotient(sum_s_n / (static_cast<double>(n) * n)).sum();
  return mean;
}

// ---------------------------------------------------------------------------------------------
// Events on a filter

bool KalmanEstimator::apply_tracker(Step& st, const TrackerSample& s, double* nis, Quat* q_ref_pred, Vec3* axis_log_lik,
                                    double* nis_expected) const {
  st.f.predict((s.t_exposure - st.t).to_seconds(), noise(st.det));
  st.t = std::max(st.t, s.t_exposure);
  if (q_ref_pred != nullptr) *q_ref_pred = st.f.attitude();
  const Quat c = ref_from_st(s.tracker);
  const Mat3 r_slow = Mat3::Identity() * lambda_.slow_var_rad2();
  const bool ok = st.f.update_tracker(s.q_inertial_from_st, c, tracker_covariance(s.tracker, st.f.rate()), kcfg_.gate_nis, nis,
                                      axis_log_lik, &r_slow, nis_expected);
  if (ok) st.newest_exposure[s.tracker - 1] = s.t_exposure;
  return ok;
}

// The sensors' departure is motion or a step of one sensor's offset, and only the trackers can
// tell which: each offset is made uncertain by its sensor's mean departure.
void KalmanEstimator::open_offsets(KalmanFilter& f, const Vec3& departure_rad_s) {
  for (int i = 0; i < 3; ++i) f.inflate(KalmanFilter::kBias + i, departure_rad_s[i] * departure_rad_s[i]);
}

void KalmanEstimator::enter_manoeuvre(Step& st, double rate_var, double accel_var, const Vec3& departure) const {
  if (!st.det.manoeuvre) {
    st.det.entered_at = st.t;
    st.det.departure_rad_s = departure;
  }
  st.det.manoeuvre = true;
  st.det.until = st.t + kcfg_.manoeuvre_hold;
  st.det.inflated_at = st.t;
  // A slew turns about one axis: its acceleration is a·u, with u the direction of the rates'
  // departure, so the jerk's PSD goes to each reference axis as u_i² (the diagonal of u·uᵀ),
  // relative to the largest, with a floor for the direction's own noise and for motion that
  // turns away from it (a new direction makes the detector fire again, and a new share).
  // Without it every axis followed its sensor's noise through a manoeuvre as if it carried the
  // whole acceleration.
  const Vec3 dep_ref = ref_from_sensor_rates_ * departure;
  if (dep_ref.squaredNorm() > 0.0) {
    const Vec3 u2 = dep_ref.cwiseAbs2() / dep_ref.squaredNorm();
    st.det.jerk_share = (u2 + Vec3::Constant(kJerkShareFloor)) / (u2.maxCoeff() + kJerkShareFloor);
  }
  for (int i = 0; i < 3; ++i) {
    st.f.inflate(KalmanFilter::kOmega + i, rate_var);
    st.f.inflate(KalmanFilter::kAlpha + i, accel_var);
  }
}

KalmanEstimator::DetectorEvent KalmanEstimator::apply_block(Step& st, const Block& b, bool detect) const {
  DetectorEvent ahead = DetectorEvent::kNone;
  if (detect && change_ahead_ && st.det.ahead_applied != *change_ahead_ && b.t_end >= *change_ahead_ - kcfg_.detector_window) {
    // Seen ahead: the model changes where the motion did (the acceleration is the unknown).
    ahead = st.det.manoeuvre ? DetectorEvent::kChange : DetectorEvent::kStart;
    enter_manoeuvre(st, 0.0, kcfg_.manoeuvre_accel_sigma_rad_s2 * kcfg_.manoeuvre_accel_sigma_rad_s2, change_ahead_departure_);
    st.det.ahead_applied = *change_ahead_;
  }
  st.f.predict((b.t_end - st.t).to_seconds(), noise(st.det));
  st.t = std::max(st.t, b.t_end);
  const auto in = st.f.update_gyro(b.mean_rad_s, b.lag_s, block_variance(b.n, b.lost));
  Detector& d = st.det;
  d.gyro_log_lik -= 0.5 * (in.nu.cwiseAbs2().cwiseQuotient(in.s_diag) + in.s_diag.array().log().matrix()).sum();
  const auto cap = static_cast<int>(d.nu.size());
  const int window = std::min(detector_blocks_, cap);
  if (d.size == window) {
    const int oldest = (d.head + cap - window) % cap;
    d.sum_nu -= d.nu[oldest];
    d.sum_s -= d.s[oldest];
  } else {
    ++d.size;
  }
  d.nu[d.head] = in.nu;
  d.s[d.head] = in.s_diag;
  d.sum_nu += in.nu;
  d.sum_s += in.s_diag;
  d.head = (d.head + 1) % cap;
  d.filled = std::min(d.filled + 1, cap);
  if (d.size < window || !detect) return ahead;
  const double stat = d.statistic();
  // A change is seen once the statistic has been above the threshold on `detect_confirm_blocks`
  // blocks in a row (within a manoeuvre, at once). Shipped: one block above 40, as before. The
  // rate-sensor noise is anti-persistent (a 0.5 s mean is off by 18.5 ″/s, Table 1, where the
  // blocks' white model says 13.2), so single windows cross 40 in quiet flight now and then, and
  // each false start costs up to 20″ for seconds. Two blocks above 30 would do better in quiet
  // flight and on the slews, but started falsely with 1 % of samples lost (docs/estimator.md,
  // Known limits, with the command that shows both).
  d.above = stat > kcfg_.detect_nis ? d.above + 1 : 0;
  if (d.above >= kcfg_.detect_confirm_blocks || (d.manoeuvre && d.above > 0)) {
    d.until = st.t + kcfg_.manoeuvre_hold;
    // The motion changed (from quiet flight, or again within a manoeuvre, once per two windows,
    // which also covers a change already applied from ahead): the model says so at once (the
    // rate and acceleration it had are now uncertain by what the sensors show), rather than
    // waiting for the jerk noise.
    const bool was = d.manoeuvre;
    if (!was || st.t - d.inflated_at >= kcfg_.detector_window * 2) {
      const Vec3 mean = d.window_mean();
      const double half_window_s = 0.5 * window * kcfg_.block.to_seconds();
      enter_manoeuvre(st, mean.squaredNorm(), mean.squaredNorm() / (half_window_s * half_window_s), mean);
      // The sensors' departure is motion or a step of one sensor's offset, and only the trackers
      // can tell which: each offset is uncertain by its sensor's mean departure too. With the
      // shorter restart after a change (advance_horizon), a 100 ″/s offset step on one sensor
      // went from 13.04 to 8.37″ over the run on X (5 seeds; the joint kind 8.36″).
      open_offsets(st.f, mean);
      return was ? DetectorEvent::kChange : DetectorEvent::kStart;
    }
  } else if (d.manoeuvre && st.t > d.until && st.f.alpha().norm() < kcfg_.manoeuvre_end_accel_rad_s2) {
    d.manoeuvre = false;
    return DetectorEvent::kEnd;
  }
  return ahead;
}

void KalmanEstimator::start(const TrackerSample& s) {
  const Quat c = ref_from_st(s.tracker);
  const Quat q_ref = (s.q_inertial_from_st * c.conjugate()).normalized();
  // Keep what the rate sensors already told (a restart after persistent gate refusals).
  const bool keep = started_;
  const Vec3 b = horizon_.f.bias(), sc = horizon_.f.scale();
  const Vec3 b_sigma = horizon_.f.sigma(KalmanFilter::kBias), s_sigma = horizon_.f.sigma(KalmanFilter::kScale);
  KfVec sigma0 = KfVec::Zero();  // the residual terms: reset() sets them
  const Mat3 ref_from_st = c.toRotationMatrix();
  sigma0.segment<3>(KalmanFilter::kTheta) = (ref_from_st.cwiseAbs2() * cfg_.tracker.sigma_rad.cwiseAbs2()).cwiseSqrt();
  sigma0.segment<3>(KalmanFilter::kOmega).setConstant(kcfg_.rate_sigma0_rad_s);
  sigma0.segment<3>(KalmanFilter::kAlpha).setConstant(kcfg_.accel_sigma0_rad_s2);
  sigma0.segment<3>(KalmanFilter::kBias).setConstant(kcfg_.offset_sigma0_rad_s);
  sigma0.segment<3>(KalmanFilter::kGm).setConstant(kcfg_.gm_sigma_rad_s);
  sigma0.segment<3>(KalmanFilter::kScale).setConstant(kcfg_.scale_sigma0_rel);
  horizon_.f.reset(q_ref, sigma0);
  for (int i = 0; i < 3; ++i) {
    // Kept only while plausible (within 5σ of the ground value): a filter that went astray may
    // have sold its error as an offset or a scale factor.
    if (keep && std::abs(b[i]) < 5.0 * kcfg_.offset_sigma0_rad_s && std::abs(sc[i]) < 5.0 * kcfg_.scale_sigma0_rel) {
      horizon_.f.set_bias(i, b[i], std::max(b_sigma[i], kcfg_.offset_sigma0_rad_s));
      horizon_.f.set_scale(i, sc[i], s_sigma[i]);
    }
  }
  if (restored_ && !keep) set_calibration(*restored_);
  const Vec3 accel_sigma = keep ? horizon_.det.accel_sigma_rad_s2 : Vec3::Constant(kcfg_.accel_sigma_quiet_rad_s2);
  // The companion's quiet motion is the residual model's: its α starts at the floor and rises
  // only if the data ask (from the quiet filter's start, orbital_jitter was 3.63 / 4.13 / 4.87″
  // against 3.57 / 4.11 / 4.81″).
  const Vec3 companion_accel_sigma = keep ? companion_.det.accel_sigma_rad_s2 : Vec3::Constant(kcfg_.accel_sigma_min_rad_s2);
  horizon_.det = Detector{};
  horizon_.det.accel_sigma_rad_s2 = accel_sigma;
  horizon_.t = s.t_exposure;
  horizon_.newest_exposure = {};
  horizon_.newest_exposure[s.tracker - 1] = s.t_exposure;
  if (companion_on_) reseed_companion(companion_accel_sigma);
  started_ = true;
  consecutive_gated_ = 0;
  gated_trackers_ = 0;
  ++counters_.kalman_resets;
}

// Unsynchronised trackers give no simultaneous pairs; the other tracker's newest result, carried
// to this exposure by the filter's own motion between the two (its rate is known to ≈ 1 ″/s in
// quiet flight, so 0.5 s adds ≈ 0.5″), is one. Each result is carried at most once.
void KalmanEstimator::propagated_pair(const TrackerSample& s, const Quat& q_ref_pred) {
  auto& other = applied_[2 - s.tracker];
  if (!other || other->paired) return;
  const Duration dt = (s.t_exposure - other->s.t_exposure).abs();
  if (dt <= cfg_.fusion.pair_tolerance || dt > cfg_.fusion.max_propagation) return;  // simultaneous: paired on arrival
  const Quat delta_ref = other->q_ref_post.conjugate() * q_ref_pred;
  const Quat c_other = ref_from_st(other->s.tracker);
  const Quat q_other_now = (other->s.q_inertial_from_st * c_other.conjugate() * delta_ref * c_other).normalized();
  const double carry_rad = diag_sqrt(horizon_.f.rate_cov()).norm() * dt.to_seconds();
  other->paired = true;
  if (s.tracker == 1) add_lambda_pair(s.q_inertial_from_st, q_other_now, carry_rad);
  else add_lambda_pair(q_other_now, s.q_inertial_from_st, carry_rad);
}

// Covariance matching of the quiet motion model: the mean normalised innovation of the tracker
// results says whether the model predicts the motion as well as it claims. It should average 3
// (its degrees of freedom) plus what the trackers' slow error (tracker.slow_sigma_arcsec, or the
// value Λ's pairs measure where larger; not a state: it cannot be told from the attitude over
// minutes) adds to it; matched to 3 alone, α grew until the motion model's own spread had taken
// the slow error's place, and the filter, trusting its motion less, passed more of the
// trackers' white noise (orbital 1.34 / 1.81 / 2.07″; docs/estimator.md). Both means are leaky
// over about `adapt_updates` results, and the RMS moves by at most ±2 % per result, so a few
// outliers or a noisy minute do not swing it.
// From a start the means grow over the results seen so far (at least kAdaptFirstResults) until
// they reach `adapt_updates`: over a fixed 100 from the first result, α took most of ten minutes
// to come down from its 1 ″/s² start (a ratio of 0.8 moved α² 0.45 % per result), and the 600 s
// runs carried the loose model through their first minutes (1 s gap, X: 1.37 → 1.25″, 5 seeds).
void KalmanEstimator::adapt(Detector& d, double nis, double nis_expected) const {
  d.adapt_results = std::min(d.adapt_results + 1, std::max(1, kcfg_.adapt_updates));
  const double n = std::max(std::min(kAdaptFirstResults, kcfg_.adapt_updates), d.adapt_results);
  d.nis_mean += (std::min(nis, kcfg_.gate_nis) - d.nis_mean) / n;
  d.nis_expected_mean += (nis_expected - d.nis_expected_mean) / n;
  const double step = std::clamp(std::pow(d.nis_mean / d.nis_expected_mean, 1.0 / n), 0.98, 1.02);
  d.accel_sigma_rad_s2 = (d.accel_sigma_rad_s2 * (step * step)).cwiseMax(kcfg_.accel_sigma_min_rad_s2).cwiseMin(kcfg_.accel_sigma_max_rad_s2);
}

void KalmanEstimator::reseed_companion(std::optional<Vec3> accel_sigma_rad_s2) {
  const Vec3 accel_sigma = accel_sigma_rad_s2.value_or(companion_.det.accel_sigma_rad_s2);
  companion_ = horizon_;
  companion_.f.set_residual(residual_model_);
  companion_.f.reset_residual();
  companion_.det.accel_sigma_rad_s2 = accel_sigma;
  // The output filter: the companion, without the residual on the axes the data refuse it.
  chosen_ = companion_;
  for (int a = 0; a < 3; ++a) chosen_.f.set_residual_axis(a, residual_axes_[a]);
  sync_chosen_motion();
  companion_refusals_ = {};
}

// The output filter's quiet α per axis: the companion's where it carries the residual, the quiet
// filter's elsewhere (it does not match its own).
void KalmanEstimator::sync_chosen_motion() {
  for (int a = 0; a < 3; ++a)
    chosen_.det.accel_sigma_rad_s2[a] = residual_axes_[a] ? companion_.det.accel_sigma_rad_s2[a] : horizon_.det.accel_sigma_rad_s2[a];
}

// The two motion models compared on the same tracker result, per reference axis: `diff` is the
// companion's (with the residual) log-likelihood minus the quiet filter's. The output filter
// carries the residual on an axis once the leaky sum is above kModelSwitchNats there, and drops
// it once the sum is below −kModelSwitchNats.
void KalmanEstimator::compare_models(const Vec3& diff) {
  model_log_ratio_ = model_log_ratio_ * (1.0 - 1.0 / kModelMemoryResults) + diff;
  for (int a = 0; a < 3; ++a) {
    const bool on = residual_axes_[a] ? model_log_ratio_[a] > -kModelSwitchNats : model_log_ratio_[a] > kModelSwitchNats;
    if (on == residual_axes_[a]) continue;
    residual_axes_[a] = on;
    chosen_.f.set_residual_axis(a, on);
    ++counters_.kalman_model_switches;
  }
}

// ---------------------------------------------------------------------------------------------
// The horizon: blocks and tracker results up to t_target, in time order (a result first on a tie).

// The snapshot is at most kalman.change_window old; from it the quiet model carries each filter
// to the refused pair's exposure (the blocks in between are not fused again: the offset they
// carry is what is now unknown), the pair is applied there, and the blocks from then on open
// into the offsets, not the motion. The refused results stay counted as gated.
bool KalmanEstimator::rewind_to_quiet(const TrackerSample& s, const TrackerSample* partner) {
  const Vec3 departure = horizon_.det.departure_rad_s;
  auto rewound = [&](const Step& before, Step& out) {
    out = before;
    open_offsets(out.f, departure);
    const bool partner_ok = partner == nullptr || apply_tracker(out, *partner, nullptr);
    return apply_tracker(out, s, nullptr) && partner_ok;
  };
  Step h;
  if (!rewound(quiet_.horizon, h)) return false;
  horizon_ = h;
  if (companion_on_) {
    rewound(quiet_.companion, companion_);
    rewound(quiet_.chosen, chosen_);
    sync_chosen_motion();
  }
  change_ahead_.reset();
  consecutive_gated_ = 0;
  gated_trackers_ = 0;
  ++counters_.kalman_offset_rewinds;
  return true;
}

void KalmanEstimator::start_shadow(const Block& b) {
  const Vec3 departure = horizon_.det.departure_rad_s;
  auto begin = [&](const Step& before, Step& out) {
    out = before;
    open_offsets(out.f, departure);
    apply_block(out, b, false);
  };
  begin(quiet_.horizon, shadow_.horizon);
  if (companion_on_) {
    begin(quiet_.companion, shadow_.companion);
    begin(quiet_.chosen, shadow_.chosen);
  }
  shadow_.confirmed = 0;
  shadow_.active = true;
}

bool KalmanEstimator::shadow_tracker(const TrackerSample& s) {
  double nis = 0.0, nis_expected = 3.0;
  if (!apply_tracker(shadow_.horizon, s, &nis, nullptr, nullptr, &nis_expected)) {
    shadow_.active = false;  // the quiet model does not predict it: the motion did change
    return false;
  }
  adapt(shadow_.horizon.det, nis, nis_expected);
  if (companion_on_) {
    double nis_c = 0.0, expected_c = 3.0;
    if (apply_tracker(shadow_.companion, s, &nis_c, nullptr, nullptr, &expected_c)) adapt(shadow_.companion.det, nis_c, expected_c);
    apply_tracker(shadow_.chosen, s, nullptr);
  }
  if (settles_shadow(s)) ++shadow_.confirmed;
  if (shadow_.confirmed < kFalseStartResults) return false;
  // The quiet model predicted every result since the start, including results taken long
  // enough after it for any real change of motion to show: the start was the sensors' noise.
  adopt_shadow();
  ++counters_.kalman_tracker_updates;
  return true;
}

template <class OnBlock, class OnResult>
void KalmanEstimator::for_each_queued(OnBlock&& on_block, OnResult&& on_result) const {
  std::size_t bi = 0, pi = 0;
  for (;;) {
    const Block* b = bi < blocks_size_ ? &blocks_[(blocks_head_ + bi) % blocks_.size()] : nullptr;
    const TrackerSample* s = pi < pending_.size() ? &pending_[pi] : nullptr;
    if (b == nullptr && s == nullptr) return;
    if (s != nullptr && (b == nullptr || s->t_exposure <= b->t_end)) {
      if (!on_result(*s)) return;
      ++pi;
    } else {
      if (!on_block(*b)) return;
      ++bi;
    }
  }
}

bool KalmanEstimator::confirm_shadow_ahead() {
  if (!shadow_.active) return false;
  int expected = shadow_.confirmed;
  for (const auto& s : pending_)
    if (settles_shadow(s)) ++expected;
  if (expected < kFalseStartResults) return false;
  // The shadow's horizon filter carried over the blocks and results received (pass_ is scratch
  // until run_pass), as the horizon will carry it: every result up to the confirming ones must
  // be predicted. A refusal is left to the horizon, which drops the shadow.
  pass_ = shadow_.horizon;
  int confirmed = shadow_.confirmed;
  std::size_t results_seen = 0;
  bool refused = false;
  for_each_queued(
      [&](const Block& b) {
        if (results_seen == pending_.size()) return false;  // no result after it to confirm
        apply_block(pass_, b, false);
        return true;
      },
      [&](const TrackerSample& s) {
        ++results_seen;
        refused = !apply_tracker(pass_, s, nullptr);
        return !refused && !(settles_shadow(s) && ++confirmed >= kFalseStartResults);
      });
  if (refused || confirmed < kFalseStartResults) return false;
  adopt_shadow();
  return true;
}

bool KalmanEstimator::settles_shadow(const TrackerSample& s) const {
  return s.t_exposure - horizon_.det.entered_at >= kFalseStartSettle;
}

void KalmanEstimator::adopt_shadow() {
  horizon_ = shadow_.horizon;
  if (companion_on_) {
    companion_ = shadow_.companion;
    chosen_ = shadow_.chosen;
    sync_chosen_motion();
  }
  shadow_.active = false;
  consecutive_gated_ = 0;
  gated_trackers_ = 0;
  ++counters_.kalman_false_starts_undone;
}

void KalmanEstimator::advance_horizon(Timestamp t_target) {
  for (;;) {
    const bool has_block = blocks_size_ > 0 && blocks_[blocks_head_].t_end <= t_target;
    const bool has_tracker = !pending_.empty() && pending_.front().t_exposure <= t_target;
    if (!has_block && !has_tracker) break;
    if (has_tracker && (!has_block || pending_.front().t_exposure <= blocks_[blocks_head_].t_end)) {
      const TrackerSample s = pending_.front();
      pending_.erase(pending_.begin());
      if (!started_) {
        start(s);
        continue;
      }
      if (shadow_.active && shadow_tracker(s)) continue;
      double nis = 0.0;
      Vec3 log_lik = Vec3::Zero(), log_lik_c = Vec3::Zero();
      Quat q_pred = quat_identity();
      bool companion_ok = true, chosen_ok = true;
      if (companion_on_) {
        double nis_c = 0.0, expected_c = 3.0;
        companion_ok = apply_tracker(companion_, s, &nis_c, nullptr, &log_lik_c, &expected_c);
        if (companion_ok && !companion_.det.manoeuvre) adapt(companion_.det, nis_c, expected_c);
        chosen_ok = apply_tracker(chosen_, s, nullptr);
      }
      double nis_expected = 3.0;
      const bool ok = apply_tracker(horizon_, s, &nis, &q_pred, &log_lik, &nis_expected);
      if (companion_on_) compare_models(log_lik_c - log_lik);
      if (companion_on_ && ok) {
        // The horizon's filter took the result and the companion or the output filter did not:
        // those two have gone astray on their own (the residual's terms took up what the rate
        // sensors' noise made, a shadow adopted late), and only the horizon restarts on refusals.
        // Left alone, the output filter refused every result for the rest of a run and drifted
        // on the rate sensors, 42° after 30 min (orbital_jitter, the sensors' noise 2×, seed 5),
        // while the horizon's filter was fine. After restart_after_refusals such results in a
        // row both are taken again from the horizon's filter. Counted per tracker: with one
        // tracker refused and the other taken, the output filter is off on the axes only the
        // refused one sees well (orbital_jitter, 2×, seed 3: tracker 1 refused for 165 s, the
        // attitude about tracker 2's boresight 20-44″ off with a stated 1σ of 3″), and the
        // other's results, which it takes, do not say so.
        int& refusals = companion_refusals_[s.tracker - 1];
        refusals = companion_ok && chosen_ok ? 0 : refusals + 1;
        if (refusals >= kcfg_.restart_after_refusals) {
          reseed_companion();
          ++counters_.kalman_output_filter_resets;
        }
      }
      if (ok) {
        ++counters_.kalman_tracker_updates;
        propagated_pair(s, q_pred);
        applied_[s.tracker - 1] = Applied{s, horizon_.f.attitude(), false};
        consecutive_gated_ = 0;
        gated_trackers_ = 0;
        if (!horizon_.det.manoeuvre) adapt(horizon_.det, nis, nis_expected);
        if (companion_on_) sync_chosen_motion();
      } else {
        ++counters_.kalman_tracker_gated;
        ++counters_.tracker_outlier;
        // Every result refused for a while, from both trackers: the filter, not the trackers, is
        // off (an offset step the rate sensors sold as motion, a long dropout). Restart from the
        // newest, the offsets uncertain again. Outliers (one tracker's result at a time, a few
        // per cent) do not make four refusals in a row from both; within kalman.change_window of
        // a change of model the detector made, two do (the sensors have just been seen to depart).
        // If that change took the filters out of quiet flight, the refusals say it was not
        // motion: rewind_to_quiet() takes them back to before it, which keeps what they knew of
        // the attitude and the motion (a restart starts again from one pair of results). On a
        // 100 ″/s step of one sensor's offset it took the run from 120 s from 8.35 / 2.11 / 3.10
        // to 5.96 / 1.94 / 2.79″ (compare_estimators --only offset_step100, 5 seeds); the shadow
        // filters now take over before the trackers refuse anything, and the rewind is what is
        // left when a refused result has dropped them.
        ++consecutive_gated_;
        gated_trackers_ |= 1u << (s.tracker - 1);
        const bool after_change = horizon_.det.manoeuvre && horizon_.t - horizon_.det.inflated_at < kcfg_.change_window;
        const int refusals = after_change ? kcfg_.restart_after_change_refusals : kcfg_.restart_after_refusals;
        if (consecutive_gated_ >= refusals && gated_trackers_ == 3u) {
          const bool pair = last_refused_ && last_refused_->tracker != s.tracker &&
                            (last_refused_->t_exposure - s.t_exposure).abs() <= cfg_.fusion.pair_tolerance;
          // quiet_ holds the filters from before the block that started this manoeuvre.
          const bool entered_recently = horizon_.det.manoeuvre && horizon_.t - horizon_.det.entered_at < kcfg_.change_window;
          if (!(entered_recently && rewind_to_quiet(s, pair ? &*last_refused_ : nullptr))) {
            ++counters_.tracker_outlier_forced;
            start(s);
          }
        }
        last_refused_ = s;
      }
      continue;
    }
    const Block b = blocks_[blocks_head_];
    blocks_head_ = (blocks_head_ + 1) % blocks_.size();
    --blocks_size_;
    learn_rate_noise(b);
    if (!started_) continue;
    // A copy per block of quiet flight (three filters, ≈ 30 KB; no allocation): what the shadow
    // filters and the rewind start from if this block starts a manoeuvre.
    if (!horizon_.det.manoeuvre) {
      quiet_.horizon = horizon_;
      if (companion_on_) {
        quiet_.companion = companion_;
        quiet_.chosen = chosen_;
      }
    }
    if (companion_on_) {
      apply_block(companion_, b);
      apply_block(chosen_, b);
    }
    const bool was_quiet = !horizon_.det.manoeuvre;
    switch (apply_block(horizon_, b)) {
      case DetectorEvent::kStart: ++counters_.kalman_manoeuvre_starts; break;
      case DetectorEvent::kChange: ++counters_.kalman_motion_changes; break;
      case DetectorEvent::kEnd: ++counters_.kalman_manoeuvre_ends; break;
      case DetectorEvent::kNone: break;
    }
    if (was_quiet && horizon_.det.manoeuvre) {
      start_shadow(b);
    } else if (shadow_.active) {
      apply_block(shadow_.horizon, b, false);
      if (companion_on_) {
        apply_block(shadow_.companion, b, false);
        apply_block(shadow_.chosen, b, false);
      }
    }
    if (shadow_.active && (!horizon_.det.manoeuvre || horizon_.t - horizon_.det.entered_at > kcfg_.change_window)) shadow_.active = false;
    ++counters_.kalman_gyro_blocks;
    const auto held = horizon_.f.scale_considered();
    for (int i = 0; i < 3; ++i) scale_blocks_[i] += held[i] ? 0 : 1;
    if (change_ahead_ && horizon_.t >= *change_ahead_) change_ahead_.reset();
  }
}

// ---------------------------------------------------------------------------------------------
// Output: the horizon's filter brought to t_j with everything fed since.

// pass_ = the horizon's filter brought to the newest sample. A manoeuvre it detects (the horizon
// in quiet flight) is remembered, and the pass is run again from the horizon with the model
// switched where the motion changed: else the outputs of the next second would carry what the
// quiet model made of the onset.
void KalmanEstimator::run_pass() {
  for (int attempt = 0; attempt < 2; ++attempt) {
    pass_ = companion_on_ ? chosen_ : horizon_;
    bool detected = false;
    for_each_queued(
        [&](const Block& b) {
          const auto event = apply_block(pass_, b);
          const bool own = event == DetectorEvent::kStart || event == DetectorEvent::kChange;
          if (own && pass_.det.ahead_applied != b.t_end && (!change_ahead_ || *change_ahead_ < b.t_end) && attempt == 0) {
            change_ahead_ = b.t_end;
            change_ahead_departure_ = pass_.det.window_mean();
            detected = true;
            return false;
          }
          return true;
        },
        [&](const TrackerSample& s) {
          apply_tracker(pass_, s, nullptr);
          return true;
        });
    if (detected) continue;
    apply_partial_block(pass_, true);
    return;
  }
}

// The block being summed, as far as it goes (once it holds half a block).
void KalmanEstimator::apply_partial_block(Step& st, bool detect) const {
  if (cur_n_ < min_block_samples_ || !last_gyro_t_ || *last_gyro_t_ <= st.t) return;
  Block partial;
  partial.t_end = *last_gyro_t_;
  partial.n = cur_n_;
  partial.lost = cur_lost_;
  partial.mean_rad_s = cur_sum_ / cur_n_;
  const Timestamp block_start = Timestamp::from_ns(cur_index_ * kcfg_.block.ns());
  partial.lag_s = (*last_gyro_t_ - block_start).to_seconds() - cur_t_sum_s_ / cur_n_;
  apply_block(st, partial, detect);
}

// Until a tracker result exposed after it arrives (≈ 1.5 s), a departure of the rate sensors from
// quiet flight is a manoeuvre, one sensor's offset step or their noise, and the outputs had to
// take it for a manoeuvre: a 100 ″/s step cost up to 150″ and the rate with it, a start on noise
// up to 20″. The step hypothesis is the shadow filters' model (quiet motion, each offset opened by
// its sensor's departure) carried to the newest sample, from the horizon's shadow, or, while the
// horizon has not reached the start the output pass found ahead, from the horizon's filter with
// the offsets opened where the pass changed model. The rate sensors choose between the two: a
// manoeuvre's acceleration keeps the innovations of a quiet model growing, so the step hypothesis
// is out once its newest 0.2 s departs beyond χ² kOnsetChi2 (the onset term's test), or while
// the blocks since the split are likelier under the manoeuvre model (Σ log-likelihood, diagonal
// S). A result it does not predict rules it out too.
KalmanEstimator::StepHypothesis KalmanEstimator::run_step_hypothesis() {
  const Step* from = nullptr;
  bool to_open = false;  // the offsets open at the first block that ends at or after open_at
  Timestamp open_at;
  if (shadow_.active) {
    from = companion_on_ ? &shadow_.chosen : &shadow_.horizon;
  } else if (change_ahead_ && !horizon_.det.manoeuvre && pass_.det.manoeuvre) {
    from = companion_on_ ? &chosen_ : &horizon_;
    to_open = true;
    open_at = *change_ahead_ - kcfg_.detector_window;
  }
  if (from == nullptr) return StepHypothesis::kNone;
  step_ = *from;
  bool refused = false;
  for_each_queued(
      [&](const Block& b) {
        if (to_open && b.t_end >= open_at) {
          open_offsets(step_.f, change_ahead_departure_);
          to_open = false;
        }
        apply_block(step_, b, false);
        return true;
      },
      [&](const TrackerSample& s) {
        refused = !apply_tracker(step_, s, nullptr);
        return !refused;
      });
  if (refused || to_open) return StepHypothesis::kNone;
  apply_partial_block(step_, false);
  double recent_chi2 = 0.0;
  step_.det.recent_mean(kOnsetBlocks, recent_chi2);
  const bool favoured = recent_chi2 <= kOnsetChi2 && step_.det.gyro_log_lik > pass_.det.gyro_log_lik;
  return favoured ? StepHypothesis::kFavoured : StepHypothesis::kAlive;
}

// What the filter's covariance leaves out of the attitude's: the trackers' slow error
// (tracker.slow_sigma_arcsec per axis, minutes, or as measured: LambdaEstimator::slow_var_rad2),
// which it follows instead of averaging, and Λ's error, a constant it takes for white
// (tracker_covariance). Both come in each tracker's share per reference axis (inverse-variance
// weights of one result of each, diagonal; tracker 2's share is all of it when only its results
// are recent, none when only tracker 1's are): the slow error in full (the shares sum to one),
// and in tracker 2's share Λ's 1σ and both trackers' slow error once more (Λ is their
// difference), as the joint kind states it. Neither tracker recent (a dropout): the estimate
// still carries what both put in it.
Mat3 KalmanEstimator::slow_attitude_cov(bool has1, bool has2) const {
  const double slow2 = lambda_.slow_var_rad2();
  if (!has1 && !has2) has1 = has2 = true;
  Vec3 w2 = Vec3::Zero();
  if (has2 && !has1) w2.setOnes();
  else if (has1 && has2) {
    const Mat3 st1_from_st2 = lambda_.lambda().toRotationMatrix().transpose();
    const Vec3 var1 = cfg_.tracker.sigma_rad.cwiseAbs2();
    const Vec3 var2 = st1_from_st2.cwiseAbs2() * cfg_.tracker.sigma_rad.cwiseAbs2();
    w2 = var1.cwiseQuotient(var1 + var2);
  }
  const Vec3 var = Vec3::Constant(slow2) + w2.cwiseAbs2().cwiseProduct(lambda_.sigma_st1_rad().cwiseAbs2() + Vec3::Constant(2.0 * slow2));
  return var.asDiagonal();
}

EstimatorOutput KalmanEstimator::output_at(Timestamp t) {
  advance_horizon(t - kcfg_.horizon);
  confirm_shadow_ahead();
  EstimatorOutput out;
  out.t = t;
  out.sequence = sequence_++;
  const bool gyro_recent = last_gyro_t_ && t - *last_gyro_t_ <= cfg_.gyro.max_extrapolation;
  const std::uint64_t gyro_faults = counters_.gyro_rejected_time + counters_.gyro_rejected_value + counters_.gyro_gaps;
  // A gap still inside the output pass (or just behind the horizon) weakens the newest estimate.
  const bool gap_recent = last_gap_end_ && t - *last_gap_end_ <= kcfg_.horizon + kcfg_.block;
  const bool degraded = gyro_faults != gyro_faults_at_last_output_ || !gyro_recent || gap_recent;
  gyro_faults_at_last_output_ = gyro_faults;

  if (started_) {
    run_pass();
    pass_.f.predict((t - pass_.t).to_seconds(), noise(pass_.det));
    // The filter the output comes from: the pass, or the step hypothesis while the rate sensors
    // favour it. While the step hypothesis predicts every result, neither is ruled out, and the
    // output's error about the one chosen is a mixture: P_chosen + p_other·d dᵀ, d the distance
    // between the two estimates and p_other the probability of the one not chosen, from their
    // rate-sensor log-likelihoods since the split (equal prior odds). That goes into the stated
    // 1σ (ref axes, per axis), not into the estimate. Measured (accuracy_kalman_test): with the
    // distance only for outputs from the hypothesis, the offset step's worst outputs (from the
    // manoeuvre model) stated 9–16″ with errors of 75–142″; with the whole distance whichever
    // was chosen, each real slew onset stated 470–710″ (largest axis) for 1.5 s, errors 20–50″.
    const Step* from = &pass_;
    Mat3 hyp_att_cov = Mat3::Zero(), hyp_rate_cov = Mat3::Zero();
    if (const StepHypothesis h = run_step_hypothesis(); h != StepHypothesis::kNone) {
      step_.f.predict((t - step_.t).to_seconds(), noise(step_.det));
      const double ll_step_over_manoeuvre = std::clamp(step_.det.gyro_log_lik - pass_.det.gyro_log_lik, -50.0, 50.0);
      const double p_step = 1.0 / (1.0 + std::exp(-ll_step_over_manoeuvre));
      const double p_other = h == StepHypothesis::kFavoured ? 1.0 - p_step : p_step;
      hyp_att_cov = p_other * error_rotvec(step_.f.attitude(), pass_.f.attitude()).cwiseAbs2().asDiagonal();
      hyp_rate_cov = p_other * (pass_.f.rate() - step_.f.rate()).cwiseAbs2().asDiagonal();
      if (h == StepHypothesis::kFavoured) {
        from = &step_;
        ++counters_.kalman_step_outputs;
      }
    }
    const Step& pass = *from;

    const Quat& body = cfg_.q_ref_from_body;
    const Mat3 body_from_ref = body.toRotationMatrix().transpose();
    out.q_inertial_from_body = (pass.f.attitude() * body).normalized();
    out.omega_body_rad_s = body_from_ref * pass.f.rate();
    // The trackers whose results are recent enough to carry the estimate.
    const Duration recent = kcfg_.horizon + cfg_.predictor.max_epoch_gap;
    const auto& ne = pass.newest_exposure;
    const bool has1 = ne[0] && t - *ne[0] <= recent, has2 = ne[1] && t - *ne[1] <= recent;
    out.sigma_attitude_rad =
        diag_sqrt(body_from_ref * (pass.f.attitude_cov() + slow_attitude_cov(has1, has2) + hyp_att_cov) * body_from_ref.transpose());
    const Mat3 rate_cov = body_from_ref * (pass.f.rate_cov() + hyp_rate_cov) * body_from_ref.transpose() +
                          Mat3::Identity() * (kcfg_.rate_jitter_rad_s * kcfg_.rate_jitter_rad_s);
    // A manoeuvre's first half second: the motion has changed, the detector has not fired yet,
    // and the quiet model's covariance does not know. The newest 0.2 s of rate-sensor
    // innovations do: when they depart from the filter beyond χ² 16 (3 dof), and their 1 s mean
    // is beyond χ² 8 as well, the rate's stated variance takes their mean departure too. The
    // second condition matters: the blocks' noise is anti-persistent (larger over 0.2 s than the
    // model says, cancelling over 1 s), and on χ² 16 alone the term fired in quiet flight often
    // enough to take the 30 min orbital rate NEES from 2.38 to 1.96 (seed 1; 2.33 with both).
    // The 0.5 s mean, the detector's, cancels less: with it the term fired on 6.4 % of the
    // quiet-flight outputs instead of 2.3 % (slew 2 °/s, seed 1). It changes the stated 1σ only,
    // not the estimate. Before it, 98 % of the rate NEES on a slew came from those outputs (errors up to 200 ″/s against a stated 2 ″/s).
    double onset_chi2 = 0.0, long_chi2 = 0.0;
    const Vec3 onset_nu = pass.det.recent_mean(kOnsetBlocks, onset_chi2);
    pass.det.recent_mean(onset_long_blocks_, long_chi2);
    Mat3 onset_cov = Mat3::Zero();
    if (onset_chi2 > kOnsetChi2 && long_chi2 > kOnsetLongChi2) {
      const Vec3 onset_body = body_from_ref * (ref_from_sensor_rates_ * onset_nu);
      onset_cov = (onset_body.cwiseAbs2()).asDiagonal();
    }
    out.sigma_rate_rad_s = diag_sqrt(rate_cov + onset_cov);
    if (has1 && has2) out.source = OutputSource::kPredict;
    else if (has1 || has2) out.source = OutputSource::kSingle;
    else if (gyro_recent) out.source = OutputSource::kGyro;
    if (has1) out.flags |= kFlagTracker1Valid;
    if (has2) out.flags |= kFlagTracker2Valid;
    const auto newest = std::max(ne[0].value_or(Timestamp{}), ne[1].value_or(Timestamp{}));
    out.epoch_age = t - newest;
    if (pass.f.sigma(KalmanFilter::kBias).maxCoeff() < 0.25 * kcfg_.offset_sigma0_rad_s) out.flags |= kFlagOffsetCalibrated;
    if (pass.f.sigma(KalmanFilter::kScale).maxCoeff() < 0.5 * kcfg_.scale_sigma0_rel) out.flags |= kFlagScaleCalibrated;
    if (pass.det.manoeuvre) out.flags |= kFlagRateChanging;
  }
  if (lambda_.in_flight()) out.flags |= kFlagLambdaInFlight;
  count_output(out, degraded, counters_);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Calibration: k = k_ground·(1 + s), b = b_ground + k_ground·b̂ (the filter's offset is in rad/s).

CalibrationState KalmanEstimator::calibration() const {
  CalibrationState c;
  c.params = ground_;
  for (int i = 0; i < 3; ++i) c.rate_noise.variance_ratio[i] = rate_noise_.ratio[i];
  c.rate_noise.measured_s = static_cast<double>(rate_noise_.terms) / onset_long_blocks_;
  if (!started_) {
    if (!restored_) return c;
    CalibrationState r = *restored_;
    r.rate_noise = c.rate_noise;
    return r;
  }
  for (int i = 0; i < 3; ++i) {
    const double k_g = ground_.scale_per_rad_s[i];
    c.params.scale_per_rad_s[i] = k_g * (1.0 + horizon_.f.scale()[i]);
    c.params.offset[i] = ground_.offset[i] + k_g * horizon_.f.bias()[i];
    c.offset_updates[i] = static_cast<std::uint32_t>(std::min<std::uint64_t>(counters_.kalman_gyro_blocks, 0xffffffffu));
    c.scale_updates[i] = static_cast<std::uint32_t>(std::min<std::uint64_t>(scale_blocks_[i], 0xffffffffu));
  }
  return c;
}

// On every filter that runs (the companion and the output filter too, once started: an import
// during flight reaches the outputs).
void KalmanEstimator::set_calibration(const CalibrationState& s) {
  for (Step* st : {&horizon_, &companion_, &chosen_}) {
    if (st != &horizon_ && !(companion_on_ && started_)) continue;
    for (int i = 0; i < 3; ++i) {
      const double k_g = ground_.scale_per_rad_s[i];
      st->f.set_bias(i, (s.params.offset[i] - ground_.offset[i]) / k_g, kcfg_.restored_offset_sigma_rad_s);
      st->f.set_scale(i, s.params.scale_per_rad_s[i] / k_g - 1.0, kcfg_.restored_scale_sigma_rel);
    }
  }
}

// A state that measured no noise (the ground values of a reset command, the joint kind's)
// leaves this run's measurement alone: the noise is the units', not a calibration to undo.
bool KalmanEstimator::import_calibration(const CalibrationState& s) {
  if (!calibration_valid(s)) return false;
  restored_ = s;
  if (started_) set_calibration(s);
  if (s.rate_noise.measured_s > 0.0) restore_rate_noise(s.rate_noise);
  return true;
}

}  // namespace orientd
