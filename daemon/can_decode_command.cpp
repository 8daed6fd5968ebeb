#include "daemon/can_decode_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "io/can_frame.hpp"
#include "io/csv.hpp"
#include "io/dbc.hpp"
#include "io/housekeeping_codec.hpp"
#include "io/output_codec.hpp"

namespace orientd {
namespace {

// Groups the frames of one kind of set (IDs base .. base + per_set - 1) by counter and hands
// each group to `decode`, which says whether it was a valid set.
struct SetCollector {
  std::uint32_t base = 0;
  std::size_t per_set = 1;
  std::function<bool(const std::vector<io::CanFrame>&, double t, int& counter)> decode;
  std::vector<io::CanFrame> pending;
  std::vector<double> times;
  std::uint64_t valid = 0, invalid = 0, gaps = 0, cut = 0;
  bool seen = false;  // a short set before any other was cut by the capture's start
  int last_counter = -1;
  double t = 0;

  bool owns(const io::CanFrame& f) const { return !f.extended && f.id >= base && f.id < base + per_set; }
  void add(const io::CanFrame& f, double time) {
    // A new set starts at a different counter or when the set is full.
    if (!pending.empty() && (pending.front().data[0] != f.data[0] || pending.size() == per_set)) flush(false);
    t = time;
    pending.push_back(f);
  }
  void flush(bool at_end) {
    if (pending.empty()) return;
    const bool first = !seen;
    seen = true;
    // A capture starts and stops at arbitrary instants: a short set at either edge is cut, not
    // damaged. Anywhere else a short set means lost frames.
    if (pending.size() < per_set && (first || at_end)) {
      ++cut;
      pending.clear();
      return;
    }
    int counter = -1;
    if (pending.size() == per_set && decode(pending, t, counter)) {
      ++valid;
      times.push_back(t);
      if (last_counter >= 0 && counter != static_cast<std::uint8_t>(last_counter + 1)) ++gaps;
      last_counter = counter;
    } else {
      ++invalid;
    }
    pending.clear();
  }
  void interval_ms(double& mean, double& max) const {
    mean = max = 0;
    for (std::size_t i = 1; i < times.size(); ++i) {
      const double dt = (times[i] - times[i - 1]) * 1e3;
      mean += dt;
      max = std::max(max, dt);
    }
    if (times.size() > 1) mean /= static_cast<double>(times.size() - 1);
  }
};

// Errors against the truth row nearest each output's time (within half an output period).
struct TruthComparison {
  std::vector<io::TruthSample> truth;
  Vec3 att_sq = Vec3::Zero(), predict_att_sq = Vec3::Zero();
  double rate_sq = 0, worst_att = 0;
  std::uint64_t n = 0, unmatched = 0, n_predict = 0;

  // Returns the attitude error (NaN when not compared).
  Vec3 add(const EstimatorOutput& o) {
    const Vec3 none = Vec3::Constant(std::nan(""));
    if (truth.empty() || o.source == OutputSource::kNone) return none;
    const auto it = std::lower_bound(truth.begin(), truth.end(), o.t, [](const io::TruthSample& s, Timestamp t) { return s.t < t; });
    const io::TruthSample* best = nullptr;
    for (auto c : {it, it == truth.begin() ? it : it - 1})
      if (c != truth.end() && (!best || std::llabs((c->t - o.t).ns()) < std::llabs((best->t - o.t).ns()))) best = &*c;
    if (!best || std::llabs((best->t - o.t).ns()) > 50'000'000) {
      ++unmatched;
      return none;
    }
    const Vec3 att = error_rotvec(best->q_inertial_from_body, o.q_inertial_from_body) / kRadPerArcsec;
    const double rate = (o.omega_body_rad_s - best->omega_body_rad_s).norm() / kRadPerArcsec;
    att_sq += att.cwiseProduct(att);
    rate_sq += rate * rate;
    worst_att = std::max(worst_att, att.norm());
    ++n;
    if (o.source == OutputSource::kPredict) predict_att_sq += att.cwiseProduct(att), ++n_predict;
    return att;
  }
};

// The DBC's reading of a set against the codec's: each named signal within `tol` of its value.
struct DbcCrossCheck {
  io::Dbc dbc;
  std::uint64_t sets = 0, mismatches = 0;
  std::string first_mismatch;

  void check(const std::vector<io::CanFrame>& frames, int counter, const std::vector<std::pair<std::string, double>>& want, double tol_default,
             const std::map<std::string, double>& tol) {
    std::map<std::string, double> got;
    for (const auto& f : frames) {
      std::map<std::string, double> v;
      io::decode_frame(dbc, f, v);
      for (const auto& [k, x] : v) {
        if (k.size() > 8 && k.compare(k.size() - 8, 8, ".Counter") == 0 && x != counter) note(k, x, counter);
        got[k] = x;
      }
    }
    ++sets;
    for (const auto& [k, x] : want) {
      const auto it = got.find(k);
      const auto t = tol.find(k);
      if (it == got.end()) note(k + " (missing)", 0, x);
      else if (std::fabs(it->second - x) > (t == tol.end() ? tol_default : t->second)) note(k, it->second, x);
    }
  }
  void note(const std::string& k, double got, double want) {
    if (mismatches++ == 0) first_mismatch = k + ": DBC " + std::to_string(got) + ", codec " + std::to_string(want);
  }
};

}  // namespace

int run_can_decode_command(const CanDecodeOptions& o) {
  std::ifstream in(o.path);
  if (!in) return std::fprintf(stderr, "orientd can-decode: cannot read %s\n", o.path.c_str()), 1;
  const io::OutputCodecConfig cfg{static_cast<std::uint32_t>(o.base_id), o.fd};
  TruthComparison cmp;
  if (!o.truth_path.empty()) {
    auto t = io::read_truth_csv(o.truth_path);
    if (!t.ok()) return std::fprintf(stderr, "orientd can-decode: %s\n", t.error.c_str()), 1;
    cmp.truth = std::move(t.value);
  }
  const Duration fc_offset = Duration::from_seconds(o.fc_offset_s);
  DbcCrossCheck dbc;
  if (!o.dbc_path.empty()) {
    std::string why;
    if (!io::load_dbc(o.dbc_path, dbc.dbc, why)) return std::fprintf(stderr, "orientd can-decode: %s\n", why.c_str()), 1;
  }
  double first_t = -1;
  SetCollector out;
  out.base = cfg.base_id;
  out.per_set = o.fd ? 1 : io::kOutputClassicFrames;
  out.decode = [&](const std::vector<io::CanFrame>& frames, double t, int& counter) {
    const auto d = io::decode_output(frames, cfg);
    if (!d) return false;
    counter = d->counter;
    if (!dbc.dbc.empty() && !o.fd) {
      const EstimatorOutput& x = d->output;
      const Vec3 w = x.omega_body_rad_s / kRadPerArcsec;
      dbc.check(frames, counter,
                {{"ORIENTD_TIME.TimeTag", static_cast<double>(x.t.ns() / 1000)},
                 {"ORIENTD_Q01.Q0", x.q_inertial_from_body.w()}, {"ORIENTD_Q01.Q1", x.q_inertial_from_body.x()},
                 {"ORIENTD_Q23.Q2", x.q_inertial_from_body.y()}, {"ORIENTD_Q23.Q3", x.q_inertial_from_body.z()},
                 {"ORIENTD_RATE_XY.OmegaX", w.x()}, {"ORIENTD_RATE_XY.OmegaY", w.y()}, {"ORIENTD_RATE_Z_STATUS.OmegaZ", w.z()},
                 {"ORIENTD_RATE_Z_STATUS.Source", static_cast<double>(x.source)},
                 {"ORIENTD_RATE_Z_STATUS.Window", x.window}, {"ORIENTD_RATE_Z_STATUS.Flags", static_cast<double>(x.flags & 0xFF)},
                 {"ORIENTD_RATE_Z_STATUS.EpochAge", x.epoch_age.to_seconds()},
                 {"ORIENTD_ACCURACY.SigmaAttX", x.sigma_attitude_rad.x() / kRadPerArcsec},
                 {"ORIENTD_ACCURACY.SigmaAttY", x.sigma_attitude_rad.y() / kRadPerArcsec},
                 {"ORIENTD_ACCURACY.SigmaAttZ", x.sigma_attitude_rad.z() / kRadPerArcsec},
                 {"ORIENTD_ACCURACY.SigmaRateX", x.sigma_rate_rad_s.x() / kRadPerArcsec},
                 {"ORIENTD_ACCURACY.SigmaRateY", x.sigma_rate_rad_s.y() / kRadPerArcsec},
                 {"ORIENTD_ACCURACY.SigmaRateZ", x.sigma_rate_rad_s.z() / kRadPerArcsec}},
                1e-6, {{"ORIENTD_RATE_XY.OmegaX", 1e-3}, {"ORIENTD_RATE_XY.OmegaY", 1e-3}, {"ORIENTD_RATE_Z_STATUS.OmegaZ", 1e-3}});
    }
    EstimatorOutput on_daemon_clock = d->output;
    if (d->output.flags & kFlagFcTime) on_daemon_clock.t = d->output.t - fc_offset;
    if (first_t < 0) first_t = t;
    const Vec3 err = t - first_t >= o.skip_s && t - first_t <= o.until_s ? cmp.add(on_daemon_clock) : Vec3::Constant(std::nan(""));
    if (o.print_sets)
      std::printf("set %3u t_j %s flags 0x%02X source %s M %d q [%.9f %.9f %.9f %.9f] w [%.3f %.3f %.3f] arcsec/s"
                  " err [%.1f %.1f %.1f] arcsec 1sigma [%.1f %.1f %.1f] arcsec [%.1f %.1f %.1f] arcsec/s\n", d->counter,
                  io::format_seconds(d->output.t).c_str(), d->output.flags & 0xFFu, to_string(d->output.source), d->output.window,
                  d->output.q_inertial_from_body.w(), d->output.q_inertial_from_body.x(), d->output.q_inertial_from_body.y(),
                  d->output.q_inertial_from_body.z(), d->output.omega_body_rad_s.x() / kRadPerArcsec,
                  d->output.omega_body_rad_s.y() / kRadPerArcsec, d->output.omega_body_rad_s.z() / kRadPerArcsec, err.x(), err.y(),
                  err.z(), d->output.sigma_attitude_rad.x() / kRadPerArcsec, d->output.sigma_attitude_rad.y() / kRadPerArcsec,
                  d->output.sigma_attitude_rad.z() / kRadPerArcsec, d->output.sigma_rate_rad_s.x() / kRadPerArcsec,
                  d->output.sigma_rate_rad_s.y() / kRadPerArcsec, d->output.sigma_rate_rad_s.z() / kRadPerArcsec);
    return true;
  };
  SetCollector hk;
  io::HousekeepingValues last_hk{};
  if (o.housekeeping_base_id >= 0) {
    hk.base = static_cast<std::uint32_t>(o.housekeeping_base_id);
    hk.per_set = o.fd ? 1 : io::kHousekeepingClassicFrames;
    hk.decode = [&](const std::vector<io::CanFrame>& frames, double, int& counter) {
      const auto d = io::decode_housekeeping(frames, hk.base, o.fd);
      if (!d) return false;
      counter = d->counter;
      last_hk = d->values;
      if (!dbc.dbc.empty() && !o.fd) {
        const io::HousekeepingValues& h = d->values;
        std::vector<std::pair<std::string, double>> want = {
            {"ORIENTD_HK_STATUS.Health", h.health}, {"ORIENTD_HK_STATUS.Mode", h.mode},
            {"ORIENTD_HK_STATUS.Uptime", h.uptime_s}, {"ORIENTD_HK_STATUS.LastSource", h.last_source},
            {"ORIENTD_HK_TRACKERS.Tracker1State", static_cast<double>(h.tracker_state[0])},
            {"ORIENTD_HK_TRACKERS.Tracker1Age", h.tracker_age_ds[0] * 0.1},
            {"ORIENTD_HK_TRACKERS.Tracker2State", static_cast<double>(h.tracker_state[1])},
            {"ORIENTD_HK_TRACKERS.Tracker2Age", h.tracker_age_ds[1] * 0.1}, {"ORIENTD_HK_TRACKERS.Window", h.window},
            {"ORIENTD_HK_TRACKERS.LambdaUpdates", h.lambda_updates}, {"ORIENTD_HK_COUNTERS1.MissedEdges", h.missed_edges},
            {"ORIENTD_HK_COUNTERS1.DeadlineMisses", h.deadline_misses}, {"ORIENTD_HK_COUNTERS1.RingDrops", h.ring_drops},
            {"ORIENTD_HK_COUNTERS1.TriggerTimeouts", h.trigger_timeouts},
            {"ORIENTD_HK_COUNTERS2.TrackerFramesRejected", h.tracker_frames_rejected},
            {"ORIENTD_HK_COUNTERS2.TrackerResultsRejected", h.tracker_results_rejected},
            {"ORIENTD_HK_COUNTERS2.CanRxRejected", h.can_rx_rejected}, {"ORIENTD_HK_COUNTERS2.CanTxFailures", h.can_tx_failures},
            {"ORIENTD_HK_LAMBDA.LambdaX", h.lambda_rotvec_arcsec[0]}, {"ORIENTD_HK_LAMBDA.LambdaY", h.lambda_rotvec_arcsec[1]},
            {"ORIENTD_HK_LAMBDA.LambdaZ", h.lambda_rotvec_arcsec[2]}};
        for (int k = 0; k < 3; ++k) {
          const std::string m = "ORIENTD_HK_SENSOR" + std::to_string(k + 1) + ".";
          const auto& c = h.sensor[static_cast<std::size_t>(k)];
          want.insert(want.end(), {{m + "OffsetCorrection", c.offset_arcsec_s}, {m + "ScaleCorrection", c.scale_ppm},
                                   {m + "OffsetUpdates", c.offset_updates}, {m + "ScaleUpdates", c.scale_updates}});
        }
        dbc.check(frames, counter, want, 1e-6, {});
      }
      return true;
    };
  }
  std::uint64_t lines = 0, unparsed = 0, other_ids = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++lines;
    std::istringstream ls(line);
    std::string ts, iface, text;
    io::CanFrame f;
    if (!(ls >> ts >> iface >> text) || ts.size() < 3 || !io::parse_can_text(text, f)) {
      ++unparsed;
      continue;
    }
    const double t = std::atof(ts.c_str() + 1);
    if (out.owns(f)) out.add(f, t);
    else if (hk.decode && hk.owns(f)) hk.add(f, t);
    else ++other_ids;
  }
  out.flush(true);
  if (hk.decode) hk.flush(true);
  double mean_ms = 0, max_ms = 0;
  out.interval_ms(mean_ms, max_ms);
  std::printf("can-decode: %llu lines, %llu output sets valid, %llu invalid or incomplete, %llu cut at the capture's edges, "
              "%llu counter gaps, %llu other IDs, %llu unparsed; set interval mean %.1f ms, max %.1f ms\n",
              static_cast<unsigned long long>(lines), static_cast<unsigned long long>(out.valid),
              static_cast<unsigned long long>(out.invalid), static_cast<unsigned long long>(out.cut),
              static_cast<unsigned long long>(out.gaps), static_cast<unsigned long long>(other_ids),
              static_cast<unsigned long long>(unparsed), mean_ms, max_ms);
  bool ok = out.valid > 0 && out.invalid == 0;
  if (hk.decode) {
    hk.interval_ms(mean_ms, max_ms);
    std::printf("can-decode: %llu housekeeping sets valid, %llu invalid or incomplete, %llu cut, %llu counter gaps; "
                "interval mean %.1f ms; last: health 0x%02X mode %u trackers %u/%u uptime %u s\n",
                static_cast<unsigned long long>(hk.valid), static_cast<unsigned long long>(hk.invalid),
                static_cast<unsigned long long>(hk.cut), static_cast<unsigned long long>(hk.gaps), mean_ms, last_hk.health,
                last_hk.mode, static_cast<unsigned>(last_hk.tracker_state[0]), static_cast<unsigned>(last_hk.tracker_state[1]),
                last_hk.uptime_s);
    ok = ok && hk.valid > 0 && hk.invalid == 0;
  }
  if (!dbc.dbc.empty()) {
    std::printf("can-decode: dbc: %llu sets decoded again with %s, %llu signal mismatches%s%s\n",
                static_cast<unsigned long long>(dbc.sets), o.dbc_path.c_str(), static_cast<unsigned long long>(dbc.mismatches),
                dbc.mismatches ? "; first: " : "", dbc.first_mismatch.c_str());
    ok = ok && dbc.mismatches == 0 && (o.fd || dbc.sets > 0);
  }
  if (!cmp.truth.empty()) {
    const double n = static_cast<double>(cmp.n > 0 ? cmp.n : 1);
    const Vec3 rms = (cmp.att_sq / n).cwiseSqrt();
    const Vec3 prms = (cmp.predict_att_sq / static_cast<double>(cmp.n_predict > 0 ? cmp.n_predict : 1)).cwiseSqrt();
    std::printf("can-decode: truth: %llu sets compared (%llu without a truth row); attitude RMS %.2f %.2f %.2f arcsec, "
                "max %.2f; rate RMS %.2f arcsec/s; %llu predicted sets: attitude RMS %.2f %.2f %.2f arcsec\n",
                static_cast<unsigned long long>(cmp.n), static_cast<unsigned long long>(cmp.unmatched), rms.x(), rms.y(), rms.z(),
                cmp.worst_att, std::sqrt(cmp.rate_sq / n), static_cast<unsigned long long>(cmp.n_predict), prms.x(), prms.y(), prms.z());
    ok = ok && cmp.n > 0;
  }
  return ok ? 0 : 2;
}

}  // namespace orientd
