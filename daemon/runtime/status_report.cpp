#include "daemon/runtime/status_report.hpp"

#include <cstdio>

#include "io/command_codec.hpp"
#include "pipeline/counters.hpp"

namespace orientd {
namespace {

const char* source_name(const StatusReport& r) { return to_string(static_cast<OutputSource>(r.snapshot.last.source)); }
const char* mode_name(const StatusReport& r) { return to_string(static_cast<io::TrackerMode>(r.snapshot.tracker_mode)); }
bool in_epoch(const StatusReport& r, int tracker) {
  return r.snapshot.last.flags & (tracker == 1 ? kFlagTracker1Valid : kFlagTracker2Valid);
}
double epoch_age_s(const StatusReport& r) { return static_cast<double>(r.snapshot.last.epoch_age_ns) * 1e-9; }
unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

std::string latency_json(const char* name, const LatencySummary& l) {
  char b[256];
  std::snprintf(b, sizeof b, "\"%s\": {\"count\": %llu, \"median_us\": %.1f, \"p99_us\": %.1f, \"p99_9_us\": %.1f, \"max_us\": %.1f}", name,
                ull(l.count), l.median_us, l.p99_us, l.p999_us, l.max_us);
  return b;
}
std::string latency_text(const char* name, const LatencySummary& l) {
  char b[256];
  std::snprintf(b, sizeof b, "  %-14s median %.1f  p99 %.1f  p99.9 %.1f  max %.1f us (%llu)\n", name, l.median_us, l.p99_us, l.p999_us,
                l.max_us, ull(l.count));
  return b;
}

}  // namespace

std::string status_json(const StatusReport& r) {
  const EstimatorSnapshot& snap = r.snapshot;
  const OutputWire& o = snap.last;
  const auto* sa = r.sigma_attitude_arcsec;
  const auto* sr = r.sigma_rate_arcsec_s;
  std::string s;
  char b[512];
  // The joint kind's prediction window M; null for a kind without one (kalman), not a 0 that
  // reads as an empty window.
  char window[16] = "null";
  if (r.window_estimator) std::snprintf(window, sizeof window, "%d", o.window);
  std::snprintf(b, sizeof b,
                "{\"healthy\": %s, \"unhealthy_reason\": \"%s\", \"uptime_s\": %.1f, \"cycles\": %llu, \"source\": \"%s\", \"window\": %s, "
                "\"epoch_age_s\": %.1f, \"flags\": %u, \"tracker1_in_epoch\": %s, \"tracker2_in_epoch\": %s,\n",
                r.healthy ? "true" : "false", r.reason.c_str(), r.uptime_s, ull(snap.cycles), source_name(r), window, epoch_age_s(r),
                o.flags, in_epoch(r, 1) ? "true" : "false", in_epoch(r, 2) ? "true" : "false");
  s += b;
  std::snprintf(b, sizeof b, " \"sigma_attitude_arcsec\": [%.2f, %.2f, %.2f], \"sigma_rate_arcsec_s\": [%.2f, %.2f, %.2f],\n", sa[0], sa[1],
                sa[2], sr[0], sr[1], sr[2]);
  s += b;
  std::snprintf(b, sizeof b, " \"tracker_mode\": \"%s\", \"trackers\": [", mode_name(r));
  s += b;
  for (int i = 0; i < 2; ++i) {
    const StatusReport::Tracker& t = r.trackers[i];
    std::snprintf(b, sizeof b, "%s{\"heard\": %s, \"age_s\": %.1f, \"valid\": %s}", i ? ", " : "", t.heard ? "true" : "false", t.age_s,
                  t.valid ? "true" : "false");
    s += b;
  }
  s += "],\n \"calibration\": {";
  const auto& cal = snap.calibration;
  for (int i = 0; i < 3; ++i) {
    std::snprintf(b, sizeof b,
                  "%s\"sensor%d\": {\"scale_per_rad_s\": %.9g, \"offset\": %.9g, \"offset_updates\": %u, \"scale_updates\": %u, "
                  "\"noise_variance_ratio\": %.4g}",
                  i ? ", " : "", i + 1, cal.params.scale_per_rad_s[i], cal.params.offset[i], cal.offset_updates[i], cal.scale_updates[i],
                  cal.rate_noise.variance_ratio[i]);
    s += b;
  }
  std::snprintf(b, sizeof b, ", \"noise_measured_s\": %.0f", cal.rate_noise.measured_s);
  s += b;
  std::snprintf(b, sizeof b, "},\n \"lambda\": [%.12f, %.12f, %.12f, %.12f],\n", snap.lambda[0], snap.lambda[1], snap.lambda[2],
                snap.lambda[3]);
  s += b;
  if (snap.tracker_slow_sigma_arcsec >= 0.0)
    std::snprintf(b, sizeof b, " \"tracker_slow_sigma_measured_arcsec\": %.3f,\n", snap.tracker_slow_sigma_arcsec);
  else
    std::snprintf(b, sizeof b, " \"tracker_slow_sigma_measured_arcsec\": null,\n");
  s += b;
  s += " \"runtime_counters\": {";
  const char* sep = "\"";
#define ORIENTD_STATUS_JSON(name) s += sep + std::string(#name) + "\": " + std::to_string(r.counters.name), sep = ", \"";
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_STATUS_JSON)
#undef ORIENTD_STATUS_JSON
  s += "},\n \"estimator_counters\": {";
  sep = "\"";
#define ORIENTD_STATUS_JSON_E(name) s += sep + std::string(#name) + "\": " + std::to_string(snap.counters.name), sep = ", \"";
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_STATUS_JSON_E)
#undef ORIENTD_STATUS_JSON_E
  s += "}";
  if (r.simulated)  // simulator time 0 on the monotonic clock, and the run it was generated for
    s += ",\n \"sim_epoch_ns\": " + std::to_string(r.sim_epoch_ns) + ", \"sim_run_ns\": " + std::to_string(r.sim_run_ns);
  if (!r.time_sync.empty()) s += ",\n \"time_sync\": " + r.time_sync;
  s += ",\n \"latency\": {" + latency_json("send_minus_tj", r.send_minus_tj) + ", " + latency_json("trigger_wake", r.trigger_wake) + ", " +
       latency_json("output_wake", r.output_wake) + "}}\n";
  return s;
}

std::string status_text(const StatusReport& r) {
  const EstimatorSnapshot& snap = r.snapshot;
  const OutputWire& o = snap.last;
  const auto* sa = r.sigma_attitude_arcsec;
  const auto* sr = r.sigma_rate_arcsec_s;
  const bool t1 = in_epoch(r, 1), t2 = in_epoch(r, 2);
  std::string s;
  char b[512];
  // The joint kind predicts from a window of M epochs; a kind without one (kalman) is named.
  char estimator[48];
  if (r.window_estimator) std::snprintf(estimator, sizeof estimator, "window M=%d", o.window);
  else std::snprintf(estimator, sizeof estimator, "estimator %s", r.estimator_kind.c_str());
  std::snprintf(b, sizeof b,
                "orientd: %s%s, up %.1f s, %llu output cycles\n  output     source %s, %s, newest tracker epoch %.1f s old, "
                "trackers in it: %s%s\n",
                r.healthy ? "healthy" : r.starting ? "" : "UNHEALTHY: ", r.reason.c_str(), r.uptime_s, ull(snap.cycles), source_name(r),
                estimator, epoch_age_s(r), t1 ? "1 " : "", t2 ? "2" : (t1 ? "" : "none"));
  s += b;
  if (sa[0] > 0.0 || sr[0] > 0.0) {
    std::snprintf(b, sizeof b, "  accuracy   1 sigma (body x, y, z): attitude %.2f %.2f %.2f arcsec, rate %.2f %.2f %.2f arcsec/s\n", sa[0],
                  sa[1], sa[2], sr[0], sr[1], sr[2]);
    s += b;
  }
  s += std::string("  trackers   mode ") + mode_name(r);
  for (int i = 0; i < 2; ++i) {
    const StatusReport::Tracker& t = r.trackers[i];
    if (!t.heard) std::snprintf(b, sizeof b, "; %d: nothing heard", i + 1);
    else std::snprintf(b, sizeof b, "; %d: last result %.1f s ago (%s)", i + 1, t.age_s, t.valid ? "valid" : "flagged invalid");
    s += b;
  }
  s += "\n";
  const auto& cal = snap.calibration;
  for (int i = 0; i < 3; ++i) {
    std::snprintf(b, sizeof b, "  sensor %d   k %.6f unit/(deg/s), b %.4f unit (%u offset, %u scale updates)", i + 1,
                  cal.params.scale_per_rad_s[i] * kRadPerDeg, cal.params.offset[i], cal.offset_updates[i], cal.scale_updates[i]);
    s += b;
    if (cal.rate_noise.measured_s > 0.0) {
      std::snprintf(b, sizeof b, ", noise %.2fx the model's variance over %.0f s", cal.rate_noise.variance_ratio[i], cal.rate_noise.measured_s);
      s += b;
    }
    s += "\n";
  }
  std::snprintf(b, sizeof b, "  lambda     [%.9f, %.9f, %.9f, %.9f]\n", snap.lambda[0], snap.lambda[1], snap.lambda[2], snap.lambda[3]);
  s += b;
  if (snap.tracker_slow_sigma_arcsec >= 0.0)
    std::snprintf(b, sizeof b, "  trackers   slow error %.2f\" per axis, measured from the pairs\n", snap.tracker_slow_sigma_arcsec);
  else
    std::snprintf(b, sizeof b, "  trackers   slow error not measured yet (fewer than 120 pairs)\n");
  s += b;
  s += "  latency\n";
  s += latency_text("send - t_j", r.send_minus_tj) + latency_text("trigger wake", r.trigger_wake) + latency_text("output wake", r.output_wake);
  s += r.time_sync;
  s += "  runtime counters\n";
#define ORIENTD_STATUS_TEXT(name) std::snprintf(b, sizeof b, "    %-24s %llu\n", #name, ull(r.counters.name)), s += b;
  ORIENTD_RUNTIME_COUNTERS(ORIENTD_STATUS_TEXT)
#undef ORIENTD_STATUS_TEXT
  s += "  estimator counters\n";
#define ORIENTD_STATUS_TEXT_E(name) std::snprintf(b, sizeof b, "    %-24s %llu\n", #name, ull(snap.counters.name)), s += b;
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_STATUS_TEXT_E)
#undef ORIENTD_STATUS_TEXT_E
  return s;
}

}  // namespace orientd
