#include "pipeline/joint_estimator.hpp"

#include <cmath>

namespace orientd {
namespace {

std::size_t samples_for(Duration span, double rate_hz) {
  return static_cast<std::size_t>(std::ceil(span.to_seconds() * rate_hz * 1.25)) + 16;
}

}  // namespace

JointEstimator::JointEstimator(const EstimatorConfig& cfg)
    : cfg_(cfg),
      triad_(cfg.gyro),
      rates_(cfg.gyro.filter, samples_for(cfg.gyro.filter.window + cfg.gyro.filter.ma_window, cfg.gyro.nominal_rate_hz)),
      history_(samples_for(cfg.gyro_history, cfg.gyro.nominal_rate_hz)),
      lambda_(cfg.fusion),
      calibration_(cfg.calibration, triad_),
      predictor_(cfg.predictor) {}

// ---------------------------------------------------------------------------------------------
// Rate sensors

void JointEstimator::on_gyro(const GyroSample& s) {
  if (last_gyro_t_ && s.t <= *last_gyro_t_) {
    ++counters_.gyro_rejected_time;
    return;
  }
  if (!triad_.in_range(s.u)) {
    ++counters_.gyro_rejected_value;
    return;
  }
  if (last_gyro_t_ && s.t - *last_gyro_t_ > cfg_.gyro.max_gap) {
    ++counters_.gyro_gaps;
  }
  last_gyro_t_ = s.t;
  const Vec3 omega = triad_.omega_ref_rad_s(s.u, calibration_.params());
  rates_.push(RateSample{s.t, omega});
  history_.push(s.t, omega, s.u);
  ++counters_.gyro_accepted;
}

double JointEstimator::rate_scale() const {
  return 1.0 + cfg_.tracker.sigma_growth_per_deg_s * history_.newest_rate().norm() / kRadPerDeg;
}

std::optional<Quat> JointEstimator::gyro_attitude(Timestamp t) const {
  if (!anchor_) return std::nullopt;
  const auto cum = history_.cumulative_at(t);
  if (!cum) return std::nullopt;
  return (anchor_->q_ref * (anchor_cum_.conjugate() * *cum)).normalized();
}

// ---------------------------------------------------------------------------------------------
// Trackers: validation and pairing

void JointEstimator::on_tracker(const TrackerSample& s_in) {
  ++counters_.tracker_received;
  resolve_pending(s_in.t_arrival);
  if (s_in.tracker != 1 && s_in.tracker != 2) {
    ++counters_.tracker_rejected_id;
    return;
  }
  if (s_in.t_exposure > s_in.t_arrival + cfg_.limits.max_tracker_delay_error) {
    ++counters_.tracker_rejected_time;
    return;
  }
  if (s_in.t_arrival - s_in.t_exposure > cfg_.limits.max_tracker_age) {
    ++counters_.tracker_rejected_stale;
    return;
  }
  if (!s_in.valid) {
    ++counters_.tracker_flagged_invalid;
    return;
  }
  if (!is_unit_quaternion(s_in.q_inertial_from_st, cfg_.limits.unit_norm_tol)) {
    ++counters_.tracker_rejected_quat;
    return;
  }
  const int idx = s_in.tracker - 1;
  if (const auto& last = last_valid_[idx]) {
    if (s_in.t_exposure == last->t_exposure) {
      ++counters_.tracker_duplicate;
      return;
    }
    if (s_in.t_exposure < last->t_exposure) {
      ++counters_.tracker_out_of_order;
      return;
    }
  }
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
    if (idx == 0) fuse(s, partner.q_inertial_from_st, false);
    else fuse(partner, s.q_inertial_from_st, false);
    return;
  }
  pending_[idx] = s;
}

void JointEstimator::resolve_pending(Timestamp now) {
  if (pending_[0] && now - pending_[0]->t_arrival >= cfg_.fusion.pair_wait) {
    const TrackerSample s = *pending_[0];
    pending_[0].reset();
    resolve_tracker1(s);
  }
  if (pending_[1] && now - pending_[1]->t_arrival >= cfg_.fusion.pair_wait) {
    const TrackerSample s = *pending_[1];
    pending_[1].reset();
    resolve_tracker2_alone(s);
  }
}

void JointEstimator::resolve_tracker1(const TrackerSample& s1) {
  // No simultaneous partner: propagate tracker 2's newest sample to this exposure with the gyro.
  const auto& p2 = last_valid_[1];
  if (p2 && (p2->t_exposure - s1.t_exposure).abs() <= cfg_.fusion.max_propagation) {
    if (const auto d = history_.delta(p2->t_exposure, s1.t_exposure)) {
      const Quat& l = lambda_.lambda();
      // q_st1(t1) = q_st1(t2) ⊗ Δ and q_st2 = q_st1 ⊗ Λ⁻¹.
      const Quat q2_at_t1 = (p2->q_inertial_from_st * l * *d * l.conjugate()).normalized();
      fuse(s1, q2_at_t1, true);
      return;
    }
  }
  const Vec3 sigma = cfg_.tracker.sigma_rad * rate_scale();
  process_epoch(Epoch{s1.t_exposure, s1.q_inertial_from_st, sigma, EpochKind::kSingle1});
}

void JointEstimator::resolve_tracker2_alone(const TrackerSample& s2) {
  // Tracker 1 epochs are the reference; tracker 2 stands alone only when tracker 1 is silent.
  const auto& p1 = last_valid_[0];
  if (p1 && (p1->t_exposure - s2.t_exposure).abs() <= cfg_.fusion.max_propagation) return;
  const auto f = single_from_tracker2(s2.q_inertial_from_st, lambda_.lambda(), cfg_.tracker.sigma_rad * rate_scale());
  process_epoch(Epoch{s2.t_exposure, f.q_inertial_from_st1, f.sigma_st1_rad, EpochKind::kSingle2});
}

void JointEstimator::fuse(const TrackerSample& s1, const Quat& q2, bool propagated) {
  const double scale = rate_scale();
  const Vec3 sigma = cfg_.tracker.sigma_rad * scale;
  const Quat& l = lambda_.lambda();
  const FusedAttitude f = fuse_pair(s1.q_inertial_from_st, q2, l, sigma, sigma);
  const double gate = cfg_.fusion.pair_gate_sigma;
  if (f.mahalanobis2 > gate * gate) {
    // The pair disagrees. One bad epoch is better dropped than replaced by a single tracker
    // (20″ about its boresight) in a window of fused epochs; only when pairs keep disagreeing
    // does the tracker that agrees with the gyro carry on alone.
    ++counters_.pairs_rejected;
    if (++consecutive_pair_rejections_ < 3 || !last_epoch_) return;
    const auto d = history_.delta(last_epoch_->t, s1.t_exposure);
    if (!d) return;
    const Quat q_prop = last_epoch_->q_ref * *d;
    const auto single2 = single_from_tracker2(q2, l, sigma);
    const double e1 = angle_between(s1.q_inertial_from_st, q_prop);
    const double e2 = angle_between(single2.q_inertial_from_st1, q_prop);
    const double limit = cfg_.predictor.outlier_rad * scale;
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
  if (propagated) {
    ++counters_.pairs_propagated;
  } else {
    ++counters_.pairs_simultaneous;
    switch (lambda_.add_pair(s1.q_inertial_from_st, q2, gate * std::sqrt(2.0) * sigma.norm())) {
      case LambdaEstimator::Result::kGated: ++counters_.lambda_samples_rejected; break;
      case LambdaEstimator::Result::kUpdated: ++counters_.lambda_updates; break;
      case LambdaEstimator::Result::kUpdateRejected: ++counters_.lambda_rejected; break;
      case LambdaEstimator::Result::kUsed: break;
    }
  }
  process_epoch(Epoch{s1.t_exposure, f.q_inertial_from_st1, f.sigma_st1_rad, EpochKind::kFused});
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

  // Outliers. The gyro propagation of the previous epoch is a second opinion on this one: far
  // from it, the epoch is an outlier. Failing condition (4) is either a change of motion or a
  // bad epoch the pair gate could not see (an error about an axis the other tracker sees only
  // through its boresight); the gyro decides: if it sides with the fit, the epoch is the odd one.
  std::optional<Quat> q_prop;
  if (last_epoch_ && e.t - last_epoch_->t <= cfg_.predictor.max_epoch_gap)
    if (const auto d = history_.delta(last_epoch_->t, e.t)) q_prop = last_epoch_->q_ref * *d;
  std::uint64_t* outlier_counter = nullptr;
  if (q_prop) {
    if (angle_between(e.q_ref, *q_prop) > cfg_.predictor.outlier_rad * scale) {
      outlier_counter = &counters_.tracker_outlier;
    } else if (const auto fit = predictor_.fit_at(e.t); fit && !predictor_.follows(e.t, e.q_ref, threshold)) {
      if (angle_between(*q_prop, *fit) < angle_between(*q_prop, e.q_ref)) outlier_counter = &counters_.tracker_outlier_cond4;
    }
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
  if (e.kind == EpochKind::kSingle1) ++counters_.epochs_single1;
  if (e.kind == EpochKind::kSingle2) ++counters_.epochs_single2;

  if (const auto sig = history_.signal_at(e.t))
    calibration_.add_epoch(CalibrationEpoch{e.t, e.q_ref, sig->u_sum, sig->count}, counters_);

  switch (predictor_.add(e.t, e.q_ref, threshold)) {
    case Predictor::AddResult::kCut: ++counters_.cond4_fail; break;
    case Predictor::AddResult::kRestarted: ++counters_.window_restarts; break;
    case Predictor::AddResult::kRestored: ++counters_.window_restored; break;
    default: break;
  }
  if (const auto cum = history_.cumulative_at(e.t)) {
    anchor_ = e;
    anchor_cum_ = *cum;
  }
  last_epoch_ = e;
}

// ---------------------------------------------------------------------------------------------
// Output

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
  const RateEstimate rate = rates_.evaluate(gyro_stale ? *last_gyro_t_ : t);
  Quat q_ref = quat_identity();
  const auto pred = predictor_.predict(t);
  const auto gyro = gyro_attitude(t);
  if (pred && gyro) {
    if (predictor_.agrees(*pred, *gyro)) {
      q_ref = *pred;
      out.source = last_epoch_ && last_epoch_->kind != EpochKind::kFused ? OutputSource::kSingle : OutputSource::kPredict;
    } else {
      ++counters_.cond6_fail;
      predictor_.cut();
      q_ref = *gyro;
      out.source = OutputSource::kGyro;
    }
  } else if (gyro) {
    q_ref = *gyro;
    out.source = OutputSource::kGyro;
  } else if (pred) {
    q_ref = *pred;
    out.source = OutputSource::kPredict;
  }
  const Quat& body = cfg_.q_ref_from_body;
  out.q_inertial_from_body = (q_ref * body).normalized();
  out.omega_body_rad_s = body.conjugate() * rate.chosen_rad_s;
  out.window = predictor_.window();
  if (last_epoch_) {
    out.epoch_age = t - last_epoch_->t;
    if (last_epoch_->kind != EpochKind::kSingle2) out.flags |= kFlagTracker1Valid;
    if (last_epoch_->kind != EpochKind::kSingle1) out.flags |= kFlagTracker2Valid;
  }
  if (calibration_.offset_calibrated()) out.flags |= kFlagOffsetCalibrated;
  if (calibration_.scale_calibrated()) out.flags |= kFlagScaleCalibrated;
  if (lambda_.in_flight()) out.flags |= kFlagLambdaInFlight;
  if (rate.changing_axes) out.flags |= kFlagRateChanging;
  const std::uint64_t gyro_faults =
      counters_.gyro_rejected_time + counters_.gyro_rejected_value + counters_.gyro_gaps;
  if (gyro_faults != gyro_faults_at_last_output_ || rate.samples == 0 || gyro_stale) out.flags |= kFlagGyroDegraded;
  gyro_faults_at_last_output_ = gyro_faults;

  ++counters_.outputs;
  switch (out.source) {
    case OutputSource::kPredict: ++counters_.outputs_predict; break;
    case OutputSource::kGyro: ++counters_.outputs_gyro; break;
    case OutputSource::kSingle: ++counters_.outputs_single; break;
    case OutputSource::kNone: ++counters_.outputs_none; break;
  }
  return out;
}

}  // namespace orientd
