#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"
#include "sim/tracker_model.hpp"
#include "sim/trajectory.hpp"

namespace orientd::sim {
namespace {

constexpr double kOrbitRate = 2.0 * kPi / 5400.0;  // 90-minute orbit
constexpr double kSlewRamp_s = 20.0;
constexpr double kSlewCoast_s = 40.0;

Timestamp at_seconds(double t) { return Timestamp::from_ns(std::llround(t * 1e9)); }

RateProfile make_profile(const ScenarioSpec& s, Rng& rng) {
  RateProfile p;
  const double wmax = s.max_rate_deg_s * kRadPerDeg;
  if (s.motion == "orbital" || s.motion == "orbital_jitter" || s.motion == "slew" || s.motion == "slew2")
    p.base_rad_s = Vec3(0, -kOrbitRate, 0);
  if (s.motion == "orbital_jitter") {
    // The attitude-control residual: per axis, six sinusoids of the attitude at log-uniform
    // frequencies in 0.005–0.1 Hz, together control_residual_arcsec RMS. As rates: A·2πf, a
    // quarter period ahead.
    const double a = s.control_residual_arcsec * kRadPerArcsec * std::sqrt(2.0 / kControlResidualTerms);
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < kControlResidualTerms; ++k) {
        const double f = kControlResidualLowHz * std::pow(kControlResidualHighHz / kControlResidualLowHz, rng.uniform());
        p.jitter.push_back({Vec3::Unit(axis) * (a * 2.0 * kPi * f), f, rng.uniform(0.0, 2.0 * kPi) + 0.5 * kPi});
      }
  }
  if (s.motion == "constant") p.base_rad_s = Vec3(0.3, -0.2, 0.4).normalized() * (0.5 * kRadPerDeg);
  if (s.motion == "accel") {
    // At rest until slew_start (offset calibration), then uniform acceleration to max by the end.
    p.segments.push_back({s.slew_start_s, s.duration_s - s.slew_start_s, s.accel_axis.normalized(), 0.0, wmax});
  }
  if (s.motion == "slew" || s.motion == "slew2") {
    // Accelerate / coast / decelerate about a fixed axis, like the paper's Fig. 6.
    const double w = s.motion == "slew2" ? 2.0 * kRadPerDeg : wmax;
    const Vec3 axis = Vec3(0.2, 0.3, 1.0).normalized();
    const double ramp = kSlewRamp_s, coast = kSlewCoast_s;
    p.segments.push_back({s.slew_start_s, ramp, axis, 0.0, w});
    p.segments.push_back({s.slew_start_s + ramp, coast, axis, w, w});
    p.segments.push_back({s.slew_start_s + ramp + coast, ramp, axis, w, 0.0});
  }
  if (s.jitter) {
    for (int k = 0; k < 2; ++k) {
      const double f = k == 0 ? 0.03 : 1.7;
      const double a = (k == 0 ? 0.2 : 1.0) * kRadPerArcsec;
      p.jitter.push_back({uniform_vec3(rng, 0.5, 1.0) * a, f,
                          rng.uniform(0.0, 2.0 * kPi)});
    }
  }
  return p;
}

Vec3 random_unit(Rng& rng) {
  return normal_vec3(rng).normalized();
}

}  // namespace

ScenarioData generate(const ScenarioSpec& s) {
  Rng rng(s.seed * 0x2545F4914F6CDD1Dull + 17);
  ScenarioData out;
  EstimatorConfig& cfg = out.config;
  cfg = with_feed_rule(s.base_config, s.feed);

  // Tracker mounting: st1 = body; st2 = st1 turned by γ about X1 (boresights γ apart).
  const Quat st1_from_st2 = q_st1_from_st2(s.boresight_angle_deg);
  out.true_lambda = st1_from_st2.conjugate();  // Λ = q_st2_from_st1
  // 1σ per axis, so the error's size is about √3 of it; in a random direction.
  cfg.fusion.lambda_ground =
      (out.true_lambda * exp_rotvec(normal_vec3(rng) * (s.lambda_ground_error_arcsec * kRadPerArcsec))).normalized();
  cfg.tracker.sigma_rad = s.tracker_sigma_arcsec * kRadPerArcsec;
  cfg.tracker.sigma_growth_per_deg_s = s.tracker_sigma_growth_per_deg_s;

  // Rate sensors: ground values in the config; the truth differs.
  std::array<double, 3> k_true{}, b_true{};
  std::array<Vec3, 3> axis_true{};
  for (int i = 0; i < 3; ++i) {
    const auto& g = cfg.gyro.sensors[i];
    k_true[i] = g.scale_per_rad_s * (1.0 + s.scale_error_rel * rng.normal());
    b_true[i] = g.offset + g.scale_per_rad_s * s.offset_error_arcsec_s * kRadPerArcsec * rng.normal();
    axis_true[i] = (exp_rotvec(random_unit(rng) * (s.misalignment_arcsec * kRadPerArcsec)) * g.axis_ref).normalized();
    out.true_scale_per_rad_s[i] = k_true[i];
  }

  Rng traj_rng(s.seed * 31 + 5);
  const RateProfile profile = make_profile(s, traj_rng);
  const Vec3 q0_axis = random_unit(rng);
  const Quat q0 = exp_rotvec(q0_axis * rng.uniform(0.0, kPi));
  const double rate_hz = cfg.gyro.nominal_rate_hz;
  auto cancelled = [&] { return s.cancel != nullptr && s.cancel->load(std::memory_order_relaxed); };
  const Truth truth(profile, q0, s.duration_s + 2.0, rate_hz, s.cancel);
  if (cancelled()) return out.cancelled = true, out;

  // Rate sensors at 700 Hz.
  std::array<GyroNoiseChannel, 3> noise = {GyroNoiseChannel(s.noise, s.seed * 101 + 1),
                                           GyroNoiseChannel(s.noise, s.seed * 101 + 2),
                                           GyroNoiseChannel(s.noise, s.seed * 101 + 3)};
  Rng walk(s.seed * 7 + 3);
  Rng timing(s.seed * 19 + 7);
  auto in_gap = [&](double t) {
    for (const auto& g : s.gyro_gaps)
      if (t >= g.start_s && t < g.start_s + g.length_s) return true;
    return false;
  };
  const auto n_gyro = static_cast<std::size_t>(std::floor(s.duration_s * rate_hz)) + 1;
  out.gyro.reserve(n_gyro);
  std::array<double, 3> bias = b_true;
  const double walk_step = s.bias_walk_arcsec_s_per_sqrt_s * kRadPerArcsec * std::sqrt(1.0 / rate_hz);
  for (std::size_t n = 0; n < n_gyro; ++n) {
    if (n % 4096 == 0 && cancelled()) return out.cancelled = true, out;
    const Timestamp t = Timestamp::from_ns(std::llround(static_cast<double>(n) * 1e9 / rate_hz));
    const double ts = t.to_seconds();
    // The conversion happens up to gyro_time_jitter_s off the stamp.
    const Vec3 w = truth.omega_at(ts + s.gyro_time_jitter_s * timing.uniform(-1.0, 1.0));
    const bool missing = in_gap(ts) || (n > 0 && timing.uniform() < s.gyro_missing_probability);
    GyroSample g{t, {}};
    for (int i = 0; i < 3; ++i) {
      bias[i] += k_true[i] * walk_step * walk.normal();
      double step = 0.0;
      for (const auto& st : s.gyro_steps)
        if (st.sensor == i && ts >= st.t_s) step += k_true[i] * st.step_rad_s;
      const double u = k_true[i] * (axis_true[i].dot(w) + noise[i].next()) + bias[i] + step;
      g.u[i] = std::clamp(u, 0.0, 5000.0);  // the sensor saturates at its supply rails
    }
    if (!missing) out.gyro.push_back(g);
  }
  out.true_offset_end = bias;
  for (const auto& st : s.gyro_steps) out.true_offset_end[st.sensor] += k_true[st.sensor] * st.step_rad_s;

  // Trackers at 1 Hz, delivered one tick late; rows in arrival order.
  Rng trk(s.seed * 13 + 11);
  Rng lf(s.seed * 23 + 1);
  // Low-frequency error per tracker and axis: three sinusoids, periods 60–600 s log-uniform.
  struct Lf { Vec3 amp, freq, phase; };
  std::array<std::array<Lf, 3>, 2> lf_terms{};
  const double lf_a = s.tracker_lf_sigma_arcsec * kRadPerArcsec * std::sqrt(2.0 / 3.0);
  for (auto& tr_terms : lf_terms)
    for (auto& term : tr_terms)
      for (int a = 0; a < 3; ++a) {
        term.amp[a] = lf_a;
        term.freq[a] = 1.0 / (60.0 * std::pow(10.0, lf.uniform()));
        term.phase[a] = lf.uniform(0.0, 2.0 * kPi);
      }
  auto lf_error = [&](int id, double t) {
    Vec3 e = Vec3::Zero();
    for (const auto& term : lf_terms[id - 1])
      for (int a = 0; a < 3; ++a) e[a] += term.amp[a] * std::sin(2.0 * kPi * term.freq[a] * t + term.phase[a]);
    return e;
  };
  for (int k = 0; k * 1.0 <= s.duration_s; ++k) {
    for (int id = 1; id <= 2; ++id) {
      const double te = k * 1.0 + (id == 2 ? s.tracker2_offset_s : 0.0);
      const double ta = te + s.tracker_delay_s + s.tracker_delay_jitter_s * trk.uniform(-1.0, 1.0);
      if (ta > s.duration_s || te < 0.0) continue;
      if (id == 2 && s.tracker2_dead_after_s >= 0.0 && te >= s.tracker2_dead_after_s &&
          !(s.tracker2_back_after_s >= 0.0 && te >= s.tracker2_back_after_s))
        continue;
      TrackerSample ts;
      ts.t_exposure = at_seconds(te);
      ts.t_arrival = at_seconds(ta);
      ts.tracker = id;
      const Quat q_body = truth.q_at(te);
      Quat q_st = id == 1 ? q_body : (q_body * st1_from_st2).normalized();
      if (id == 2 && s.tracker2_shift_at_s >= 0.0 && te >= s.tracker2_shift_at_s)
        q_st = (q_st * exp_rotvec(s.tracker2_shift_arcsec * kRadPerArcsec)).normalized();
      const double rate_deg_s = truth.omega_at(te).norm() / kRadPerDeg;
      const Vec3 sigma = s.tracker_sigma_arcsec * kRadPerArcsec * (1.0 + s.tracker_sigma_growth_per_deg_s * rate_deg_s);
      Vec3 xi = tracker_error_rotvec(sigma, trk) + lf_error(id, te);
      const bool lost = trk.uniform() < s.tracker_loss_probability;
      if (s.outlier_probability > 0.0 && trk.uniform() < s.outlier_probability) {
        const Vec3 axis = random_unit(trk);
        xi += axis * (trk.uniform(0.02, 1.0) * kRadPerDeg);
      }
      ts.q_inertial_from_st = (q_st * exp_rotvec(xi)).normalized();
      ts.valid = !(s.dropout_start_s >= 0.0 && te >= s.dropout_start_s && te < s.dropout_start_s + s.dropout_length_s);
      if (!ts.valid) ts.q_inertial_from_st = quat_identity();
      if (!lost) out.trackers.push_back(ts);
    }
  }
  if (s.tracker2_shift_at_s >= 0.0 && s.tracker2_shift_at_s <= s.duration_s)  // Λ at the end of the run
    out.true_lambda = (st1_from_st2 * exp_rotvec(s.tracker2_shift_arcsec * kRadPerArcsec)).conjugate().normalized();
  std::stable_sort(out.trackers.begin(), out.trackers.end(),
                   [](const TrackerSample& a, const TrackerSample& b) { return a.t_arrival < b.t_arrival; });

  auto phase = [&](const char* name, double a, double b) {
    out.phases.push_back({name, at_seconds(a), at_seconds(std::min(b, s.duration_s + 1.0))});
  };
  if (s.motion == "slew" || s.motion == "slew2") {
    const double t0 = s.slew_start_s, t1 = t0 + kSlewRamp_s, t2 = t1 + kSlewCoast_s, t3 = t2 + kSlewRamp_s;
    phase("before", 0.0, t0);
    phase("slew", t0, t3);
    phase("accel", t0, t1);
    phase("coast", t1, t2);
    phase("decel", t2, t3);
    phase("after", t3, s.duration_s + 1.0);
  }
  if (s.tracker2_shift_at_s >= 0.0) {
    // The 30 s after tracker 2's mount shift, and the rest of the run.
    phase("shift", s.tracker2_shift_at_s, s.tracker2_shift_at_s + 30.0);
    phase("shifted", s.tracker2_shift_at_s + 30.0, s.duration_s + 1.0);
  }
  if (s.dropout_start_s >= 0.0) {
    phase("dropout", s.dropout_start_s, s.dropout_start_s + s.dropout_length_s);
    phase("recover", s.dropout_start_s + s.dropout_length_s + 30.0, s.duration_s + 1.0);
  }
  if (s.tracker2_dead_after_s >= 0.0 && s.tracker2_back_after_s >= 0.0) {
    phase("dead2", s.tracker2_dead_after_s, s.tracker2_back_after_s);
    phase("back2", s.tracker2_back_after_s, s.tracker2_back_after_s + 30.0);
  } else if (s.tracker2_dead_after_s >= 0.0) {
    phase("dead2", s.tracker2_dead_after_s + 30.0, s.duration_s + 1.0);
  }
  for (const auto& st : s.gyro_steps) phase("gyrostep", st.t_s + 30.0, s.duration_s + 1.0);
  for (const auto& g : s.gyro_gaps) {
    phase("gap", g.start_s, g.start_s + g.length_s);
    phase("gap+30s", g.start_s, g.start_s + g.length_s + 30.0);
    phase("aftergap", g.start_s + g.length_s + 30.0, s.duration_s + 1.0);
  }

  // Truth at the output instants.
  out.feed = s.feed;
  const std::int64_t offset_ns =
      s.truth_offset_s >= 0.0 ? static_cast<std::int64_t>(std::llround(s.truth_offset_s * 1e9)) : s.feed.phase.ns();
  const std::int64_t period_ns = s.feed.period.ns();
  // Up to one period past the end: the replay's last output is the first whose feed takes the
  // last sample, up to a period after it.
  for (std::int64_t j = 0; static_cast<double>(j * period_ns + offset_ns) * 1e-9 <= s.duration_s + s.feed.period.to_seconds() + 1e-9; ++j) {
    const Timestamp t = Timestamp::from_ns(j * period_ns + offset_ns);
    out.truth.push_back({t, truth.q_at(t.to_seconds()), truth.omega_at(t.to_seconds())});
  }
  return out;
}

}  // namespace orientd::sim
