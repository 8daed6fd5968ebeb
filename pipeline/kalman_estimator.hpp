// `estimator.kind = "kalman"`: a multiplicative error-state Kalman filter on a delayed fusion
// horizon (PX4 EKF2's idea, with the MEKF of Lefferts, Markley and Shuster for the attitude).
//
// Rate-sensor samples are summed into block means on a fixed grid (kalman.block, 50 ms). Block
// means and tracker results are fused in time order at the horizon, which trails the newest
// output instant by kalman.horizon (1.25 s): a tracker result, ≈ 1 s late, is applied at its
// exposure time without re-propagation. Each output copies the horizon's filter and brings it to
// t_j with everything fed since (the closed blocks, the results still waiting for the horizon and
// the block being summed), then predicts the last part with the motion model: the time tag is
// exact, and the newest rate data counts. Filter math: pipeline/kalman_filter.hpp. Design and
// measured figures: docs/estimator.md.
#pragma once

#include <optional>
#include <vector>

#include "pipeline/estimator.hpp"
#include "pipeline/kalman_filter.hpp"
#include "pipeline/lambda_estimator.hpp"
#include "pipeline/rate_sensors.hpp"

namespace orientd {

class KalmanEstimator final : public Estimator {
 public:
  explicit KalmanEstimator(const EstimatorConfig& cfg);

  void on_gyro(const GyroSample& s) override;
  void on_tracker(const TrackerSample& s) override;
  EstimatorOutput output_at(Timestamp t_j) override;

  const EstimatorCounters& counters() const override { return counters_; }
  CalibrationState calibration() const override;
  bool import_calibration(const CalibrationState& s) override;
  Quat lambda() const override { return lambda_.lambda(); }
  bool set_lambda(const Quat& l) override { return lambda_.set_lambda(l); }
  std::optional<double> measured_slow_sigma_rad() const override { return lambda_.measured_slow_sigma_rad(); }

 private:
  struct Block {
    Timestamp t_end;   // the filter's time for this mean
    Vec3 mean_rad_s;   // per sensor, ground k and b applied
    int n = 0;
    std::uint64_t lost = 0;  // samples lost in the gaps that ended inside this block
    double lag_s = 0;  // t_end − the samples' mean time
  };
  // The rate-sensor innovations over the detector window, as a χ² with 3 degrees of freedom.
  struct Detector {
    std::array<Vec3, 64> nu{};
    std::array<Vec3, 64> s{};
    int size = 0, head = 0;
    int filled = 0;  // entries held (up to 64), for means longer than the window
    Vec3 sum_nu = Vec3::Zero(), sum_s = Vec3::Zero();
    bool manoeuvre = false;
    Timestamp entered_at;  // the newest entry from quiet flight ...
    Vec3 departure_rad_s = Vec3::Zero();  // ... and the sensors' mean departure that made it
    // A manoeuvre's jerk per reference axis, as a share of kalman.jerk_manoeuvre's PSD: its
    // acceleration lies along the departure that started it or last changed it (enter_manoeuvre).
    Vec3 jerk_share = Vec3::Ones();
    Timestamp until;
    Timestamp inflated_at;  // the newest change of model (entered, or the motion changed again)
    Timestamp ahead_applied;  // the change seen ahead that this filter has applied
    // The quiet model's α RMS, matched to the tracker innovations (see adapt()).
    Vec3 accel_sigma_rad_s2 = Vec3::Zero();  // per reference axis
    double nis_mean = 3.0;
    double nis_expected_mean = 3.0;  // what nis_mean should be (adapt())
    int adapt_results = 0;           // results the two means hold (up to adapt_updates)
    int above = 0;                   // consecutive blocks with statistic() above detect_nis
    // Σ over the blocks fused of the rate-sensor innovations' log-likelihood (diagonal S), in
    // nats: two filters split from one state compare their models on the blocks since.
    double gyro_log_lik = 0.0;
    double statistic() const;
    Vec3 window_mean() const { return sum_nu / size; }  // per sensor; size > 0
    // The newest `n` blocks' mean innovation per sensor and its χ² against their stated spread.
    Vec3 recent_mean(int n, double& chi2) const;
  };
  enum class DetectorEvent { kNone, kStart, kChange, kEnd };
  struct Step {  // one filter and its detector, at time t
    KalmanFilter f;
    Detector det;
    Timestamp t;
    std::array<std::optional<Timestamp>, 2> newest_exposure{};
  };

  void close_block();
  void push_block(const Block& b);
  void advance_horizon(Timestamp t_target);
  void start(const TrackerSample& s);
  // tracker_nis against what it should average (3, more with the trackers' slow error).
  void adapt(Detector& d, double tracker_nis, double nis_expected) const;
  void compare_models(const Vec3& log_lik_diff);
  void sync_chosen_motion();
  // companion_ and chosen_ taken from horizon_ (the residual's terms from zero), with the
  // companion's quiet α RMS given, or kept.
  void reseed_companion(std::optional<Vec3> accel_sigma_rad_s2 = std::nullopt);
  // One event on a Step; the horizon counts, the output pass does not.
  // q_ref_pred, if set, gets the attitude predicted to the exposure (before the update).
  // nis_expected, if set, gets the NIS the result should average (KalmanFilter::update_tracker).
  bool apply_tracker(Step& st, const TrackerSample& s, double* nis, Quat* q_ref_pred = nullptr, Vec3* axis_log_lik = nullptr,
                     double* nis_expected = nullptr) const;
  // detect = false: the detector's window is kept, but nothing fires (the shadow filters).
  DetectorEvent apply_block(Step& st, const Block& b, bool detect = true) const;
  // From a manoeuvre start on the horizon, for kalman.change_window: the filters as they were
  // before it, carried on with the quiet model. A tracker result: true if it undid the start
  // (the result applied on the shadow filters, which became the filters).
  void start_shadow(const Block& b);
  bool shadow_tracker(const TrackerSample& s);
  // The shadow's confirmation looked for in the results already received, ahead of the horizon
  // (which reaches a result kalman.horizon_s after its exposure, ≈ 0.25 s after it arrives): true
  // if the shadow predicts them and they confirm it, and it became the filters.
  bool confirm_shadow_ahead();
  void adopt_shadow();
  // A result exposed kFalseStartSettle or more after the manoeuvre start: it can confirm the shadow.
  bool settles_shadow(const TrackerSample& s) const;
  // The blocks and results queued after the horizon, in the order advance_horizon takes them (a
  // result first on a tie): on_block(const Block&) and on_result(const TrackerSample&) return
  // false to stop.
  template <class OnBlock, class OnResult>
  void for_each_queued(OnBlock&& on_block, OnResult&& on_result) const;
  void enter_manoeuvre(Step& st, double rate_var, double accel_var, const Vec3& departure) const;
  static void open_offsets(KalmanFilter& f, const Vec3& departure_rad_s);
  // Both trackers refused just after the filters entered a manoeuvre from quiet flight: back to
  // the filters as they were before, each offset uncertain by its sensor's departure, and the
  // refused results applied there. False (nothing changed) if they are refused there too.
  bool rewind_to_quiet(const TrackerSample& s, const TrackerSample* partner);
  void run_pass();
  // The block still being summed, fused on st as far as it goes (once it holds half a block).
  void apply_partial_block(Step& st, bool detect) const;
  // A manoeuvre start from quiet flight, ahead of the horizon or on it, may be one sensor's
  // offset step or noise: step_ = the quiet model with the offsets opened at the start, carried
  // to the newest sample. kAlive: it predicts every result since, so it is not ruled out (its
  // distance from the manoeuvre's estimate, weighted by its probability, goes into the stated
  // 1σ); kFavoured: the rate sensors favour it too (the outputs then come from it, and the
  // manoeuvre's distance goes in weighted by the manoeuvre's probability; kalman_step_outputs).
  enum class StepHypothesis { kNone, kAlive, kFavoured };
  StepHypothesis run_step_hypothesis();
  KalmanProcessNoise noise(const Detector& d) const;
  Vec3 block_variance(int n, std::uint64_t lost) const;
  // The rate sensors' noise as flown, against the configured model (rate_noise_).
  void learn_rate_noise(const Block& b);
  double rate_noise_target(int sensor) const;
  void restore_rate_noise(const RateNoiseState& s);
  Mat3 tracker_covariance(int tracker, const Vec3& omega_ref) const;
  // has1, has2: the trackers with recent results.
  Mat3 slow_attitude_cov(bool has1, bool has2) const;
  // C = q_ref_from_st of tracker 1 or 2 (1, or Λ⁻¹).
  Quat ref_from_st(int tracker) const { return tracker == 1 ? quat_identity() : lambda_.lambda().conjugate(); }
  // Sets sensor offsets and scale factors from k and b (restored or commanded), trusted to the
  // restored 1σ.
  void set_calibration(const CalibrationState& s);
  void add_lambda_pair(const Quat& q1, const Quat& q2, double extra_rad);
  void propagated_pair(const TrackerSample& s, const Quat& q_ref_pred);

  EstimatorConfig cfg_;
  KalmanConfig kcfg_;
  RateSensorTriad triad_;
  SensorParams ground_;
  LambdaEstimator lambda_;
  EstimatorCounters counters_{};
  int detector_blocks_ = 10;
  int onset_long_blocks_ = 20;  // the onset term's 1 s of blocks
  Mat3 ref_from_sensor_rates_ = Mat3::Identity();  // body rate (ref axes) from the three sensors' rates
  int min_block_samples_ = 1;  // half a block's nominal count: shorter means are not fused
  // The rate sensors' noise as flown (learn_rate_noise()): the newest three seconds of blocks
  // without a lost sample, their three 1 s sums, the Hadamard terms' running mean against the
  // configured model, and the factor the block variance is scaled by (1 until the data show a
  // sensor clearly noisier than configured).
  struct RateNoise {
    static constexpr int kRing = 3 * 64 + 1;  // three 1 s windows of blocks, and the one leaving
    std::array<Vec3, kRing> block_sum{};      // Σ sample rate per block (block mean · n)
    std::array<int, kRing> block_n{};
    int head = 0;                             // where the next block goes
    int filled = 0;                           // blocks since the last break
    std::array<Vec3, 3> win_sum{};            // the three seconds' sums: [0] the newest
    std::array<int, 3> win_n{};
    std::optional<Timestamp> last_t_end;      // the newest block taken
    Vec3 ratio = Vec3::Ones();                // the running mean, a variance ratio to the model
    int terms = 0;                            // in it, one a block (up to kRateNoiseTerms_s of them)
    std::uint64_t raised_blocks = 0;          // blocks with the scale above 1 (the counter, in seconds)
    Vec3 scale2 = Vec3::Ones();               // what block_variance() multiplies by
  };
  RateNoise rate_noise_;
  double rate_noise_step_ = 1.0;  // the most the scale moves in a block (2 % a second)

  // Rate-sensor input and the block being summed.
  std::optional<Timestamp> last_gyro_t_;
  std::optional<Timestamp> last_gap_end_;
  std::int64_t cur_index_ = 0;
  Vec3 cur_sum_ = Vec3::Zero();
  int cur_n_ = 0;
  double cur_t_sum_s_ = 0;  // Σ (t − block start) of its samples
  std::uint64_t cur_lost_ = 0;  // samples lost in the gaps that ended inside it

  // Closed blocks and tracker results not yet at the horizon (fixed capacity, allocated once).
  std::vector<Block> blocks_;
  std::size_t blocks_head_ = 0, blocks_size_ = 0;
  std::vector<TrackerSample> pending_;  // sorted by exposure

  bool started_ = false;
  Step horizon_;
  // The same events on a filter that also carries the attitude-control residual
  // (predictor.residual_rms / residual_band as kalman.residual_terms second-order terms), and on
  // the output filter, which carries it on the axes where the companion predicts the tracker
  // results better than the quiet filter (compare_models). The quiet filter (horizon_) keeps the
  // books: counters, Λ pairs, calibration, restarts.
  KalmanResidualModel residual_model_{};
  bool companion_on_ = false;
  Step companion_;
  Step chosen_;
  Vec3 model_log_ratio_ = Vec3::Zero();
  // The spacecraft flies with the residual it is configured with, until the data say otherwise.
  std::array<bool, 3> residual_axes_{true, true, true};
  Step pass_;  // scratch for the output pass
  Step step_;  // scratch for the step hypothesis (run_step_hypothesis)
  // Each tracker's results in a row the horizon took and companion_ or chosen_ refused.
  std::array<int, 2> companion_refusals_{};
  // Per sensor, the horizon's blocks in which its scale factor was estimated, not held (the
  // calibration's scale_updates; KalmanFilter::set_scale_min_rate).
  std::array<std::uint64_t, 3> scale_blocks_{};
  int consecutive_gated_ = 0;       // tracker results refused in a row ...
  unsigned gated_trackers_ = 0;     // ... and from which trackers (bit 0: 1, bit 1: 2)
  // A change of motion the output pass detected ahead of the horizon (a manoeuvre's start, or a
  // change within one): the detector window before it is where the motion changed, so every
  // filter that reaches that time (the horizon, the pass run again) changes its model there,
  // before its own innovations could show it.
  std::optional<Timestamp> change_ahead_;
  Vec3 change_ahead_departure_ = Vec3::Zero();  // the pass's mean departure there, per sensor
  struct Filters {
    Step horizon, companion, chosen;
  };
  // The three filters before the horizon's newest block of quiet flight: while the horizon is in
  // a manoeuvre, before the block that started it (the shadow filters and rewind_to_quiet).
  Filters quiet_;
  struct Shadow : Filters {
    bool active = false;
    int confirmed = 0;  // results predicted, exposed kFalseStartSettle or more after the start
  };
  Shadow shadow_;
  std::optional<TrackerSample> last_refused_;  // the newest result the horizon refused
  std::array<std::optional<TrackerSample>, 2> last_valid_{};
  std::optional<CalibrationState> restored_;
  // Per tracker, its newest result applied at the horizon and the filter's attitude just after:
  // with unsynchronised trackers, the filter carries one to the other's exposure for a Λ sample.
  struct Applied {
    TrackerSample s;
    Quat q_ref_post;
    bool paired = false;
  };
  std::array<std::optional<Applied>, 2> applied_{};

  std::uint32_t sequence_ = 0;
  std::uint64_t gyro_faults_at_last_output_ = 0;
};

}  // namespace orientd
