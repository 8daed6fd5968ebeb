#include "pipeline/joint_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/input_checks.hpp"

namespace orientd {
namespace {

std::size_t samples_for(Duration span, double rate_hz) {
  return static_cast<std::size_t>(std::ceil(span.to_seconds() * rate_hz * 1.25)) + 16;
}

// A judgement by the gyro path (condition (6), the outlier limits) is widened to this many times
// the path's demonstrated error where that is larger than its configured threshold
// (JointEstimator::track_gyro_error).
constexpr double kGyroTrustSigma = 3.0;
// How many epoch-to-epoch gyro paths (clean or bridged) condition (6) needs, and within how many epochs the
// newest of them (JointEstimator::output_at).
constexpr int kGyroEvidenceEpochs = 3;

}  // namespace

JointEstimator::JointEstimator(const EstimatorConfig& cfg)
    : cfg_(cfg),
      triad_(cfg.gyro),
      rates_(cfg.gyro.filter, samples_for(cfg.gyro.filter.window + cfg.gyro.filter.ma_window, cfg.gyro.nominal_rate_hz)),
      history_(samples_for(cfg.gyro_history, cfg.gyro.nominal_rate_hz)),
      lambda_(cfg.fusion, cfg.tracker.slow_sigma_rad),
      calibration_(cfg.calibration, triad_),
      predictor_(cfg.predictor) {}

// ---------------------------------------------------------------------------------------------
// Rate sensors

void JointEstimator::on_gyro(const GyroSample& s) {
  const GyroCheck check = gyro_acceptable(s, last_gyro_t_, triad_, cfg_.gyro, counters_);
  if (check.kind == GyroCheckKind::kRefused) return;
  const bool gap = check.kind == GyroCheckKind::kAfterGap;
  Vec3 bridge = Vec3::Zero();
  if (gap) {
    // Missed edges or a stalled ADC: bridge the history at the filtered rate where the samples
    // stopped; nothing trusts a path across it (gyro_history.hpp).
    // The latest output's filtered rate (at most a period old): evaluating the filters here would
    // cost O(window) per gap on the real-time path, and under load gaps come by the thousand.
    bridge = filtered_rate_ref_;
    // A gap of a quarter of the moving average or more leaves the line fits too few samples at
    // its edge (0.2 s: 85–130 ″/s off); a few missing samples do not (and the mean's lag under a
    // slew's acceleration, ≈ 135 ″/s, would be far worse).
    if (s.t - *last_gyro_t_ >= cfg_.gyro.filter.ma_window / 4) last_gap_end_ = s.t;
  }
  last_gyro_t_ = s.t;
  const Vec3 omega = triad_.omega_ref_rad_s(s.u, calibration_.params());
  rates_.push(RateSample{s.t, omega, check.lost_samples});
  history_.push(s.t, omega, s.u, gap, bridge, check.lost_samples);  // the mean signal interpolates them
  ++counters_.gyro_accepted;
}

// The filtered rate of the latest output, not one raw sample's (≈ 1 °/s of noise, which made the
// factor average 1.77 at rest).
double JointEstimator::rate_scale() const {
  return 1.0 + cfg_.tracker.sigma_growth_per_deg_s * filtered_rate_ref_.norm() / kRadPerDeg;
}

std::optional<Quat> JointEstimator::gyro_delta(Timestamp ta, Timestamp tb) const {
  return history_.delta(ta, tb, cfg_.gyro.max_extrapolation, filtered_rate_ref_);
}

std::optional<JointEstimator::GyroAttitude> JointEstimator::gyro_attitude(Timestamp t, const Vec3& rate_ref) const {
  if (!anchor_) return std::nullopt;
  const auto cum = history_.cumulative_at(t, rate_ref);
  if (!cum) return std::nullopt;
  return GyroAttitude{(anchor_->q_ref * (anchor_cum_.conjugate() * *cum)).normalized(),
                      history_.clean(anchor_->t, t, cfg_.gyro.max_extrapolation)};
}

// ---------------------------------------------------------------------------------------------
// Trackers: validation and pairing

void JointEstimator::on_tracker(const TrackerSample& s_in) {
  ++counters_.tracker_received;
  resolve_pending(s_in.t_arrival);
  if (!tracker_acceptable(s_in, cfg_.limits, last_valid_, counters_)) return;
  const int idx = s_in.tracker - 1;
  TrackerSample s = s_in;
  s.q_inertial_from_st.normalize();
  last_valid_[idx] = s;

  const int other = 1 - idx;
  if (pending_[idx]) {
    // Superseded before its partner came: resolve it alone now.
    const TrackerSample old = *pending_[idx];
    pending_[idx].reset();
    if (idx == 0) resolve_tracker1(old); else resolve_tracker2_alone(old);
  }
  if (pending_[other] && (pending_[other]->t_exposure - s.t_exposure).abs() <= cfg_.fusion.pair_tolerance) {
    const TrackerSample partner = *pending_[other];
    pending_[other].reset();
    if (idx == 0) fuse(s, partner.q_inertial_from_st);
    else fuse(partner, s.q_inertial_from_st);
    return;
  }
  pending_[idx] = s;
}

void JointEstimator::resolve_pending(Timestamp now) {
  const bool due0 = pending_[0] && now - pending_[0]->t_arrival >= cfg_.fusion.pair_wait;
  const bool due1 = pending_[1] && now - pending_[1]->t_arrival >= cfg_.fusion.pair_wait;
  // Both due: the earlier exposure first, so that neither epoch is out of order.
  const bool second_first = due0 && due1 && pending_[1]->t_exposure < pending_[0]->t_exposure;
  auto take = [&](int idx) {
    const TrackerSample s = *pending_[idx];
    pending_[idx].reset();
    if (idx == 0) resolve_tracker1(s); else resolve_tracker2_alone(s);
  };
  if (second_first) take(1);
  if (due0) take(0);
  if (due1 && !second_first) take(1);
}

// One tracker result without a simultaneous partner (trackers not synchronised, or the
// partner's result lost or invalid) is an epoch of its own: the fit weighs it per axis, so its
// 20″ boresight hardly counts where the other tracker sees well. Fusing it with the partner's
// result propagated by the gyro instead would give that axis the gyro's angle noise (≈ 9″ over
// 0.5 s) as if it were a tracker's 2″.
//
// For Λ, though, a propagated pair is the only measurement unsynchronised trackers give: the
// newest tracker 2 result, carried to this exposure on a clean gyro path, is a Λ̃ sample whose
// weight includes the propagation's noise.
void JointEstimator::resolve_tracker1(const TrackerSample& s1) {
  const Vec3 sigma = cfg_.tracker.sigma_rad * rate_scale();
  const auto& p2 = last_valid_[1];
  // Each result is in at most one propagated pair: tracker 2's newest, unless already paired.
  if (p2 && p2->t_exposure != paired_exposure_[1] && (p2->t_exposure - s1.t_exposure).abs() <= cfg_.fusion.max_propagation) {
    if (const auto d = gyro_delta(p2->t_exposure, s1.t_exposure)) {
      const Quat& l = lambda_.lambda();
      // q_st1(t1) = q_st1(t2) ⊗ Δ and q_st2 = q_st1 ⊗ Λ⁻¹.
      const Quat q2_at_t1 = (p2->q_inertial_from_st * l * *d * l.conjugate()).normalized();
      const double prop_rad = cfg_.gyro.angle_random_walk_rad_sqrt_s * std::sqrt((p2->t_exposure - s1.t_exposure).abs().to_seconds());
      ++counters_.pairs_propagated;
      paired_exposure_ = {s1.t_exposure, p2->t_exposure};
      add_lambda_sample(s1.q_inertial_from_st, q2_at_t1, sigma, prop_rad);
    }
  }
  process_epoch(Epoch{s1.t_exposure, s1.q_inertial_from_st, sigma, EpochKind::kSingle1});
}

void JointEstimator::resolve_tracker2_alone(const TrackerSample& s2) {
  // The pair from this side when the nearest tracker 1 result is older (offsets over 0.5 s).
  const auto& p1 = last_valid_[0];
  if (p1 && p1->t_exposure != paired_exposure_[0] && (p1->t_exposure - s2.t_exposure).abs() <= cfg_.fusion.max_propagation) {
    if (const auto d = gyro_delta(p1->t_exposure, s2.t_exposure)) {
      // q_st1(t2) = q_st1(t1) ⊗ Δ; pair tracker 1 carried to t2 with tracker 2 at t2.
      const Quat q1_at_t2 = (p1->q_inertial_from_st * *d).normalized();
      const double prop_rad = cfg_.gyro.angle_random_walk_rad_sqrt_s * std::sqrt((p1->t_exposure - s2.t_exposure).abs().to_seconds());
      ++counters_.pairs_propagated;
      paired_exposure_ = {p1->t_exposure, s2.t_exposure};
      add_lambda_sample(q1_at_t2, s2.q_inertial_from_st, cfg_.tracker.sigma_rad * rate_scale(), prop_rad);
    }
  }
  const auto f = single_from_tracker2(s2.q_inertial_from_st, lambda_.lambda(), cfg_.tracker.sigma_rad * rate_scale());
  process_epoch(Epoch{s2.t_exposure, f.q_inertial_from_st1, f.sigma_st1_rad, EpochKind::kSingle2});
}

bool JointEstimator::add_lambda_sample(const Quat& q1, const Quat& q2, const Vec3& sigma, double extra_rad) {
  // The propagation's extra variance as 2·extra² (the joint kind's figure, as before).
  const Vec3 sample_sigma = lambda_.sample_sigma(sigma, 2.0 * extra_rad * extra_rad);
  switch (lambda_.add_pair(q1, q2, cfg_.fusion.pair_gate_sigma * sample_sigma.norm(), sample_sigma)) {
    case LambdaEstimator::Result::kGated: ++counters_.lambda_samples_rejected; break;
    case LambdaEstimator::Result::kUpdated: ++counters_.lambda_updates; return true;
    case LambdaEstimator::Result::kUpdateRejected: ++counters_.lambda_rejected; break;
    case LambdaEstimator::Result::kStep: ++counters_.lambda_steps; return true;
    case LambdaEstimator::Result::kUsed: break;
  }
  return false;
}

void JointEstimator::fuse(const TrackerSample& s1, const Quat& q2) {
  const double scale = rate_scale();
  const Vec3 sigma = cfg_.tracker.sigma_rad * scale;
  const Quat& l = lambda_.lambda();
  const FusedAttitude f = fuse_pair(s1.q_inertial_from_st, q2, l, sigma, sigma, lambda_.sigma_st1_rad());
  const double gate = cfg_.fusion.pair_gate_sigma;
  if (f.mahalanobis2 > gate * gate) {
    // The pair disagrees. One bad epoch is better dropped than replaced by a single tracker
    // (20″ about its boresight) in a window of fused epochs; only when pairs keep disagreeing
    // does the tracker that agrees with the gyro carry on alone.
    ++counters_.pairs_rejected;
    // Pairs that keep disagreeing may be a step of Λ itself (tracker 2's mount shifted): the
    // pair is offered to Λ's step test, which starts Λ again from the newest pairs if so.
    const auto step = lambda_.add_rejected_pair(s1.q_inertial_from_st, q2, lambda_.sample_sigma(sigma, 0.0));
    if (step == LambdaEstimator::Result::kUpdateRejected) ++counters_.lambda_rejected;
    if (step == LambdaEstimator::Result::kStep) {
      ++counters_.lambda_steps;
      consecutive_pair_rejections_ = 0;
      return;
    }
    if (++consecutive_pair_rejections_ < 3 || !last_epoch_) return;
    const auto d = gyro_delta(last_epoch_->t, s1.t_exposure);
    if (!d) return;
    const Quat q_prop = last_epoch_->q_ref * *d;
    const auto single2 = single_from_tracker2(q2, l, sigma);
    const double e1 = angle_between(s1.q_inertial_from_st, q_prop);
    const double e2 = angle_between(single2.q_inertial_from_st1, q_prop);
    const double limit = outlier_limit(s1.t_exposure - last_epoch_->t, scale);
    if (e1 <= e2 && e1 < limit) {
      process_epoch(Epoch{s1.t_exposure, s1.q_inertial_from_st, sigma, EpochKind::kSingle1});
    } else if (e2 < e1 && e2 < limit) {
      process_epoch(Epoch{s1.t_exposure, single2.q_inertial_from_st1, single2.sigma_st1_rad, EpochKind::kSingle2});
    } else {
      ++counters_.tracker_outlier;
    }
    return;
  }
  consecutive_pair_rejections_ = 0;
  ++counters_.pairs_simultaneous;
  // The pair's epoch stands on the Λ its own pair has just moved, like every epoch after it: a
  // Λ one pair older puts a step (20″/N about the trackers' weak axes after N pairs) between
  // this epoch and the next, which the predictor's short fits read as motion. StartUp (30–120 s,
  // Λ 60″ off, 5 seeds, measured 2026-12-23): 1.34 / 1.57 / 3.78″ before, 1.29 / 1.58 / 3.68″ after.
  const bool moved = add_lambda_sample(s1.q_inertial_from_st, q2, sigma, 0.0);
  const FusedAttitude used = moved ? fuse_pair(s1.q_inertial_from_st, q2, lambda_.lambda(), sigma, sigma, lambda_.sigma_st1_rad()) : f;
  process_epoch(Epoch{s1.t_exposure, used.q_inertial_from_st1, used.sigma_st1_rad, EpochKind::kFused});
}

// ---------------------------------------------------------------------------------------------
// Epochs: outlier check, then calibration, predictor and the gyro anchor

void JointEstimator::process_epoch(const Epoch& e) {
  if (last_epoch_ && e.t <= last_epoch_->t) {
    ++counters_.epochs_out_of_order;
    return;
  }
  const double scale = rate_scale();
  Vec3 threshold = cfg_.predictor.accept_rad;  // condition (4)
  if (e.kind == EpochKind::kSingle1) {
    threshold = cfg_.predictor.accept_single_rad;
  } else if (e.kind == EpochKind::kSingle2) {
    // Tracker 2's own axes seen in the reference frame.
    threshold = lambda_.lambda().toRotationMatrix().transpose().cwiseAbs() * cfg_.predictor.accept_single_rad;
  }
  threshold *= scale;
  // ξ is never tighter than the residual's own spread allows: the epoch's noise plus the fit's
  // error at its time, times accept_sigma. With ξ = 6″ against a fused epoch of ≈ 2″ (2.2″ with
  // the fit), condition (4) failed on noise alone for ≈ 2 % of epochs; each false cut costs a
  // second of gyro-only output (10–15″). A change of motion departs by far more (a slew's onset:
  // ½·a·t² ≈ 130″ in 1 s).
  const Vec3 residual_sigma = (e.sigma_rad.cwiseAbs2() + predictor_.fit_variance_at(e.t)).cwiseSqrt();
  threshold = threshold.cwiseMax(cfg_.predictor.accept_sigma * residual_sigma);

  // Outliers. The gyro propagation of the previous epoch is a second opinion on this one: far
  // from it, the epoch is an outlier. Failing condition (4) is either a change of motion or a
  // bad epoch the pair gate could not see (an error about an axis the other tracker sees only
  // through its boresight); the gyro decides: if it sides with the fit, the epoch is the odd one.
  //
  // Across short gaps (≤ 50 ms of missing samples in all) the bridged path still tells a
  // degree-sized outlier from the motion; across longer ones there is no second opinion, and an
  // epoch that fails condition (4) is held to be the odd one until three in a row say the motion
  // changed.
  std::optional<Quat> q_prop;
  bool no_opinion = false;
  if (last_epoch_ && e.t - last_epoch_->t <= cfg_.predictor.max_epoch_gap) {
    if (const auto d = gyro_delta(last_epoch_->t, e.t)) {
      q_prop = last_epoch_->q_ref * *d;
    } else if (const auto b = history_.bridged_delta(last_epoch_->t, e.t, cfg_.gyro.max_extrapolation,
                                                     Duration::from_ms(50), filtered_rate_ref_)) {
      q_prop = last_epoch_->q_ref * *b;
    } else {
      no_opinion = true;
    }
  }
  std::uint64_t* outlier_counter = nullptr;
  if (q_prop) {
    if (angle_between(e.q_ref, *q_prop) > outlier_limit(e.t - last_epoch_->t, scale)) {
      outlier_counter = &counters_.tracker_outlier;
    } else if (const auto fit = predictor_.fit_at(e.t); fit && !predictor_.follows(e.t, e.q_ref, threshold)) {
      if (angle_between(*q_prop, *fit) < angle_between(*q_prop, e.q_ref)) outlier_counter = &counters_.tracker_outlier_cond4;
    }
  } else if (no_opinion && predictor_.fit_at(e.t) && !predictor_.follows(e.t, e.q_ref, threshold)) {
    outlier_counter = &counters_.tracker_outlier_cond4;
  }
  if (outlier_counter) {
    // Three in a row means the gyro, not the tracker, is off: accept and say so.
    if (++consecutive_outliers_ < 3) {
      ++*outlier_counter;
      return;
    }
    ++counters_.tracker_outlier_forced;
  }
  consecutive_outliers_ = 0;
  if (q_prop) {
    // A bridged path measures the path's error as well as a clean one: its ≤ 50 ms at the
    // filtered rate add a few ″ at most, and with samples lost every few tenths of a second
    // (1 % of them) few paths a second long are clean. Measured only on clean paths, the error of
    // uncalibrated offsets (150″ in a second) went unseen, and every good epoch fell outside the
    // configured 120″ limit until three in a row forced one in.
    track_gyro_error(e, *q_prop);
    epochs_since_gyro_evidence_ = 0;
  } else {
    epochs_since_gyro_evidence_ = std::min(epochs_since_gyro_evidence_ + 1, kGyroEvidenceEpochs);  // saturates: only < kGyroEvidenceEpochs is asked
  }
  if (e.kind == EpochKind::kSingle1) ++counters_.epochs_single1;
  if (e.kind == EpochKind::kSingle2) ++counters_.epochs_single2;
  if (e.kind != EpochKind::kSingle2) newest_with_[0] = e.t;
  if (e.kind != EpochKind::kSingle1) newest_with_[1] = e.t;

  if (const auto sig = history_.signal_at(e.t))
    calibration_.add_epoch(CalibrationEpoch{e.t, e.q_ref, sig->u_sum, sig->count, sig->gap_time}, counters_);

  // Unsynchronised: both trackers in use, and no fused pair among the last three epochs (a lost
  // partner's result alone is not that).
  consecutive_unfused_ = e.kind == EpochKind::kFused ? 0 : consecutive_unfused_ + 1;
  predictor_.set_epochs_per_tick(consecutive_unfused_ >= 3 && tracker_recent(0) && tracker_recent(1) ? 2 : 1);
  track_prediction_error(e);
  const Predictor::AddResult added = predictor_.add(e.t, e.q_ref, threshold, e.sigma_rad);
  switch (added) {
    case Predictor::AddResult::kCut: ++counters_.cond4_fail; break;
    case Predictor::AddResult::kRestarted: ++counters_.window_restarts; break;
    case Predictor::AddResult::kRestored: ++counters_.window_restored; break;
    default: break;
  }
  if (const auto cum = history_.cumulative_at(e.t, filtered_rate_ref_)) {
    // Gyro integration starts from the fit's value at the epoch when the epoch joined it (the fit
    // averages M epochs, and a single tracker's 20″ boresight would otherwise be carried whole
    // into every gyro output and condition (6)); from the epoch itself after a cut.
    anchor_ = e;
    if (added == Predictor::AddResult::kAccepted || added == Predictor::AddResult::kRestored)
      if (const auto fit = predictor_.fit_at(e.t)) anchor_->q_ref = *fit;
    anchor_cum_ = *cum;
  }
  last_epoch_ = e;
}

// ---------------------------------------------------------------------------------------------
// Output

// The 1σ the joint kind states with each output, from what it has (docs/estimator.md, "The
// accuracy figure"):
//  - attitude from a fit (predict, single): the fit's variance at t from its epochs' σ, scaled by
//    the fit's reduced χ² when the epochs scatter more than their σ say (Predictor), plus what
//    the fit cannot average: the trackers' slow error (tracker.slow_sigma_arcsec) and Λ's own 1σ
//    in the share tracker 2 has on each axis of the newest epoch (all of it for tracker 2 alone,
//    none for tracker 1 alone), with both trackers' slow error in that share too (Λ is their
//    difference); and the fit's measured misses of new epochs beyond their noise,
//    scaled to the output's horizon (track_prediction_error);
//  - attitude from the gyro path: the newest epoch's σ and the rate's error integrated over its
//    age (linearly for the first second, as a random walk after);
//  - rate: the filter in use at the configured noise, σ(lsq) of Table 1 times the ratio Table 1
//    gives for that filter at T = 1 s (mean 11.61 / 28.62, line on averages 18.15 / 28.62); the
//    lsq σ itself while the rate is held across a gap; and what the samples lost in the window
//    leave uncancelled (RateEstimate::lost_var_*).
// Per body axis: the reference-frame variances through the mounting (diagonal part).
void JointEstimator::state_sigma(EstimatorOutput& out, const RateEstimate& rate, bool rate_uncertain) const {
  if (out.source == OutputSource::kNone) return;  // no estimate: nothing stated
  const double lsq = cfg_.gyro.filter.lsq_sigma_rad_s;
  Vec3 rate_sigma_ref = Vec3::Constant(lsq * kMeanOverLsqAt1s);
  if (rate_uncertain) rate_sigma_ref = Vec3::Constant(lsq);
  else
    for (int a = 0; a < 3; ++a)
      if (rate.changing_axes & (1u << a)) rate_sigma_ref[a] = lsq * kMaLsqOverLsqAt1s;
  // Samples lost in the window leave their share of the noise uncancelled (RateFilterBank).
  for (int a = 0; a < 3; ++a) rate_sigma_ref[a] = std::sqrt(rate_sigma_ref[a] * rate_sigma_ref[a] + rate.lost_var_chosen(a));
  Vec3 att_var_ref = Vec3::Zero();
  if (out.source == OutputSource::kGyro) {
    if (last_epoch_) {
      const double age_s = std::max(0.0, (out.t - last_epoch_->t).to_seconds());
      // The rate's stated error, or the path's demonstrated one if larger (an uncalibrated offset).
      att_var_ref = last_epoch_->sigma_rad.cwiseAbs2() +
                    (rate_sigma_ref.cwiseAbs2() * (age_s * std::max(age_s, 1.0)))
                        .cwiseMax(gyro_path_sigma_rad(out.t - last_epoch_->t).cwiseAbs2());
    }
  } else {
    att_var_ref = predictor_.stated_variance_at(out.t) + Vec3::Constant(lambda_.slow_var_rad2());
    if (const auto newest = predictor_.newest_time()) {
      const double h_s = std::max(0.0, (out.t - *newest).to_seconds());
      att_var_ref += unmodelled_rad2_per_s_.cwiseMax(0.0) * h_s;
    }
    if (last_epoch_ && last_epoch_->kind != EpochKind::kSingle1) {
      // Tracker 2's weight per axis in a fused epoch: 1 − σ_fused²/σ_1² (inverse-variance fusion).
      const Vec3 s1 = cfg_.tracker.sigma_rad * rate_scale();
      const Vec3 w2 = last_epoch_->kind == EpochKind::kFused
                          ? Vec3((Vec3::Ones() - last_epoch_->sigma_rad.cwiseAbs2().cwiseQuotient(s1.cwiseAbs2())).cwiseMax(0.0))
                          : Vec3(Vec3::Ones());
      att_var_ref += w2.cwiseProduct(lambda_.sigma_st1_rad()).cwiseAbs2();
      // Λ's 1σ is its pairs' white scatter over the window; the trackers' slow errors (minutes)
      // do not average there, and Λ carries both trackers' (it is their difference): twice
      // tracker.slow_sigma_arcsec² more in tracker 2's share. Without it the slew attitude NEES
      // was 6.09 / 6.02 (1.5 / 2 °/s; 5.12 / 5.10 with it) and orbital 2.86 (2.30).
      att_var_ref += w2.cwiseAbs2() * (2.0 * lambda_.slow_var_rad2());
    }
  }
  const Mat3 body_from_ref = cfg_.q_ref_from_body.conjugate().toRotationMatrix();
  const Mat3 r2 = body_from_ref.cwiseAbs2();
  out.sigma_attitude_rad = (r2 * att_var_ref).cwiseSqrt();
  out.sigma_rate_rad_s = (r2 * rate_sigma_ref.cwiseAbs2()).cwiseSqrt();
}

// How far the fit's prediction misses the next epoch beyond what the epoch's noise and the fit's
// own variance explain: motion the polynomial does not follow (attitude-control residual, a
// manoeuvre's onset). Per axis, as a variance per second of prediction horizon (a random walk:
// between white misses, which do not grow with the horizon, and a steady unmodelled
// acceleration, which grows with its square), averaged over about 20 epochs; the stated 1σ adds
// it for the output's own horizon (state_sigma). A horizon under a second counts as one: with
// the trackers 0.5 s apart, dividing by 0.5 s doubled white misses into "motion" (NEES 0.4).
void JointEstimator::track_prediction_error(const Epoch& e) {
  const auto fit = predictor_.fit_at(e.t);
  const auto newest = predictor_.newest_time();
  if (!fit || !newest || e.t <= *newest) return;
  const double h_s = (e.t - *newest).to_seconds();
  const Vec3 miss = log_rotvec(fit->conjugate() * e.q_ref);
  // The epoch's noise as the fit's scatter shows it, not only as configured: noisier epochs than
  // configured are not motion.
  const Vec3 explained = e.sigma_rad.cwiseAbs2().cwiseProduct(predictor_.scatter_factor()) + predictor_.stated_variance_at(e.t);
  // Averaged with its sign and clipped only where used: clipping each miss would count noise that
  // averages out as unmodelled motion.
  const Vec3 excess_per_s = (miss.cwiseAbs2() - explained) / std::max(h_s, 1.0);
  constexpr double kAlpha = 1.0 / 20.0;
  unmodelled_rad2_per_s_ += kAlpha * (excess_per_s - unmodelled_rad2_per_s_);
}

// How far the gyro path actually carries an attitude: each accepted epoch against the previous
// epoch propagated along a clean path, beyond what the two epochs' noise explains. The rate
// sensors' offsets start at their ground values, which are tens of ″/s off (the simulator draws
// 30 ″/s per axis) until the in-flight calibration has converged; an old anchor and a 50 ″/s
// offset put the gyro path ≈ 90″ from a prediction good to 2″, past condition (6)'s ζ = 76″,
// and the paper's rule then replaced the good prediction with that path for half a second at
// a time. Kept as a rate error² per axis (a miss over Δt counts as a rate error over
// Δt·max(Δt, 1 s), the same growth state_sigma states for the path: linear for a bias, a random
// walk beyond a second), a running mean over the first 10 epochs and then a 10-epoch average,
// signed and clipped only where used, as track_prediction_error.
void JointEstimator::track_gyro_error(const Epoch& e, const Quat& q_prop) {
  const double dt_s = (e.t - last_epoch_->t).to_seconds();
  if (dt_s <= 0.0) return;
  const Vec3 miss = log_rotvec(q_prop.conjugate() * e.q_ref);
  const Vec3 explained = e.sigma_rad.cwiseAbs2() + last_epoch_->sigma_rad.cwiseAbs2();
  const Vec3 excess = (miss.cwiseAbs2() - explained) / (dt_s * std::max(dt_s, 1.0));
  constexpr int kEpochs = 10;
  if (gyro_error_samples_ < kEpochs) ++gyro_error_samples_;
  gyro_error_rad2_per_s2_ += (excess - gyro_error_rad2_per_s2_) / gyro_error_samples_;
}

// The outlier limit for an epoch against the gyro propagation over `span`: the configured one,
// or the path's demonstrated error over that span if larger. With the ground offsets 60 ″/s off
// per axis (twice the simulator's default), every epoch a second after the previous one sat
// past the 120″ limit, only three in a row got in, and the window took 16 s to reach M = 5.
double JointEstimator::outlier_limit(Duration span, double scale) const {
  return std::max(cfg_.predictor.outlier_rad * scale, kGyroTrustSigma * gyro_path_sigma_rad(span).norm());
}

Vec3 JointEstimator::gyro_path_sigma_rad(Duration age) const {
  const double a_s = std::max(0.0, age.to_seconds());
  return (gyro_error_rad2_per_s2_.cwiseMax(0.0) * (a_s * std::max(a_s, 1.0))).cwiseSqrt();
}

bool JointEstimator::tracker_recent(int idx) const {
  return last_epoch_ && newest_with_[idx] && last_epoch_->t - *newest_with_[idx] <= cfg_.predictor.max_epoch_gap;
}

EstimatorOutput JointEstimator::output_at(Timestamp t) {
  resolve_pending(t);
  EstimatorOutput out;
  out.t = t;
  out.sequence = sequence_++;
  // Samples stopped (a lost trigger, a dead ADC): the filters' lines are not extrapolated beyond
  // the newest sample by more than the moving-average stage; the rate is held at its value there
  // and the output is flagged degraded. Extrapolating a 1 s line fit over a long gap amplifies
  // its noise without bound.
  const bool gyro_stale = last_gyro_t_ && t - *last_gyro_t_ > cfg_.gyro.filter.ma_window;
  // A gap inside the filter window: the line fits would run through its edges; the mean only.
  const bool gap_in_window = last_gap_end_ && t - *last_gap_end_ < cfg_.gyro.filter.window;
  const RateEstimate rate = rates_.evaluate(gyro_stale ? *last_gyro_t_ : t, rate_changing_, gap_in_window);
  rate_changing_ = rate.changing_axes;
  // After a gap the window holds too few samples for any filter: the rate is held where it was.
  const bool rate_held = rate.samples == 0 || rate.partial;
  if (!rate_held) filtered_rate_ref_ = rate.chosen_rad_s;
  Quat q_ref = quat_identity();
  const auto pred = predictor_.predict(t);
  // The gyro path from the newest epoch, extrapolated past the newest sample at the filtered rate.
  // Across a gap (or far past the newest sample) it is a bridge at the filtered rate: the output
  // then takes the prediction without condition (6) (the paper's trust in the rate sensors does
  // not hold there), and uses the bridge only when there is no prediction, flagged degraded.
  const auto gyro = gyro_attitude(t, filtered_rate_ref_);
  // Both trackers in the window (fused pairs, or unsynchronised results of each): a prediction;
  // one tracker's results only: single.
  const bool has1 = tracker_recent(0), has2 = tracker_recent(1);
  const OutputSource predicted_source = has1 && has2 ? OutputSource::kPredict : OutputSource::kSingle;
  // Condition (6) may decide for the gyro path only while its error is being measured: at least
  // kGyroEvidenceEpochs epoch-to-epoch paths (clean or bridged) so far, the newest within the
  // last kGyroEvidenceEpochs epochs. Across longer gaps (an overloaded trigger line: about 200
  // gaps in a 50 s run on the emulated PREEMPT_RT arm64 board) no path measures it,
  // gyro_path_sigma_rad says nothing, and a clean path 105″ off replaced a prediction good to 2″
  // for a second.
  const bool gyro_measured = gyro_error_samples_ >= kGyroEvidenceEpochs && epochs_since_gyro_evidence_ < kGyroEvidenceEpochs;
  const bool gyro_trusted = gyro && gyro->clean && gyro_measured;
  // Condition (6) decides for the gyro path only where that path is better than the
  // disagreement: ζ, or the path's demonstrated error at its age times kGyroTrustSigma, if
  // larger (track_gyro_error).
  const Vec3 agree_rad = anchor_ ? Vec3((kGyroTrustSigma * gyro_path_sigma_rad(t - anchor_->t))
                                             .cwiseMax(cfg_.predictor.gyro_agree_rad))
                                 : Vec3::Constant(cfg_.predictor.gyro_agree_rad);
  if (pred && gyro_trusted) {
    if (predictor_.agrees(*pred, gyro->q, agree_rad)) {
      q_ref = *pred;
      out.source = predicted_source;
    } else {
      ++counters_.cond6_fail;
      predictor_.cut();
      q_ref = gyro->q;
      out.source = OutputSource::kGyro;
    }
  } else if (pred) {
    q_ref = *pred;
    out.source = predicted_source;
  } else if (gyro) {
    q_ref = gyro->q;
    out.source = OutputSource::kGyro;
  }
  const Quat& body = cfg_.q_ref_from_body;
  out.q_inertial_from_body = (q_ref * body).normalized();
  out.omega_body_rad_s = body.conjugate() * filtered_rate_ref_;
  state_sigma(out, rate, rate_held || gyro_stale || gap_in_window);
  out.window = predictor_.window();
  if (last_epoch_) {
    out.epoch_age = t - last_epoch_->t;
    if (has1) out.flags |= kFlagTracker1Valid;
    if (has2) out.flags |= kFlagTracker2Valid;
  }
  if (calibration_.offset_calibrated()) out.flags |= kFlagOffsetCalibrated;
  if (calibration_.scale_calibrated()) out.flags |= kFlagScaleCalibrated;
  if (lambda_.in_flight()) out.flags |= kFlagLambdaInFlight;
  if (rate.changing_axes) out.flags |= kFlagRateChanging;
  const std::uint64_t gyro_faults =
      counters_.gyro_rejected_time + counters_.gyro_rejected_value + counters_.gyro_gaps;
  const bool degraded = gyro_faults != gyro_faults_at_last_output_ || rate_held || gyro_stale || gap_in_window ||
                        (gyro && !gyro->clean);
  gyro_faults_at_last_output_ = gyro_faults;
  count_output(out, degraded, counters_);
  return out;
}

}  // namespace orientd
