#include "daemon/cli/can_decode_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "daemon/cli/can_capture.hpp"
#include "daemon/cli/subcommands.hpp"
#include "io/can_frame.hpp"
#include "io/csv.hpp"
#include "io/dbc.hpp"
#include "io/housekeeping_codec.hpp"
#include "io/output_codec.hpp"

namespace orientd {
namespace {

void print_set(const io::DecodedOutput& d, const Vec3& err) {
  const EstimatorOutput& x = d.output;
  const Vec3 w = x.omega_body_rad_s / kRadPerArcsec, sa = x.sigma_attitude_rad / kRadPerArcsec,
             sr = x.sigma_rate_rad_s / kRadPerArcsec;
  std::printf("set %3u t_j %s flags 0x%02X source %s M %d q [%.9f %.9f %.9f %.9f] w [%.3f %.3f %.3f] arcsec/s"
              " err [%.1f %.1f %.1f] arcsec 1sigma [%.1f %.1f %.1f] arcsec [%.1f %.1f %.1f] arcsec/s\n",
              d.counter, io::format_seconds(x.t).c_str(), x.flags & 0xFFu, to_string(x.source), x.window,
              x.q_inertial_from_body.w(), x.q_inertial_from_body.x(), x.q_inertial_from_body.y(), x.q_inertial_from_body.z(),
              w.x(), w.y(), w.z(), err.x(), err.y(), err.z(), sa.x(), sa.y(), sa.z(), sr.x(), sr.y(), sr.z());
}

struct CaptureCounts {
  std::uint64_t lines = 0, unparsed = 0, other_ids = 0;
};

// candump -L lines, each frame to the collector of its set.
CaptureCounts read_capture(std::istream& in, SetCollector& out, SetCollector& hk) {
  CaptureCounts n;
  std::string line;
  while (std::getline(in, line)) {
    ++n.lines;
    std::istringstream ls(line);
    std::string ts, iface, text;
    io::CanFrame f;
    if (!(ls >> ts >> iface >> text) || ts.size() < 3 || !io::parse_can_text(text, f)) {
      ++n.unparsed;
      continue;
    }
    const double t = std::atof(ts.c_str() + 1);
    if (out.owns(f)) out.add(f, t);
    else if (hk.decode && hk.owns(f)) hk.add(f, t);
    else ++n.other_ids;
  }
  out.flush(true);
  if (hk.decode) hk.flush(true);
  return n;
}

// The summary lines; true when every kind of set asked for was there and valid.
bool print_summary(const CanDecodeOptions& o, const CaptureCounts& n, const SetCollector& out, const SetCollector& hk,
                   const io::HousekeepingValues& last_hk, const DbcCrossCheck& dbc, const TruthComparison& cmp) {
  double mean_ms = 0, max_ms = 0;
  out.interval_ms(mean_ms, max_ms);
  auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::printf("can-decode: %llu lines, %llu output sets valid, %llu invalid or incomplete, %llu cut at the capture's edges, "
              "%llu counter gaps, %llu other IDs, %llu unparsed; set interval mean %.1f ms, max %.1f ms\n",
              u(n.lines), u(out.valid), u(out.invalid), u(out.cut), u(out.gaps), u(n.other_ids), u(n.unparsed), mean_ms, max_ms);
  bool ok = out.valid > 0 && out.invalid == 0;
  if (hk.decode) {
    hk.interval_ms(mean_ms, max_ms);
    std::printf("can-decode: %llu housekeeping sets valid, %llu invalid or incomplete, %llu cut, %llu counter gaps; "
                "interval mean %.1f ms; last: health 0x%02X mode %u trackers %u/%u uptime %u s\n",
                u(hk.valid), u(hk.invalid), u(hk.cut), u(hk.gaps), mean_ms, last_hk.health, last_hk.mode,
                static_cast<unsigned>(last_hk.tracker_state[0]), static_cast<unsigned>(last_hk.tracker_state[1]), last_hk.uptime_s);
    ok = ok && hk.valid > 0 && hk.invalid == 0;
  }
  if (!dbc.dbc.empty()) {
    std::printf("can-decode: dbc: %llu sets decoded again with %s, %llu signal mismatches%s%s\n", u(dbc.sets), o.dbc_path.c_str(),
                u(dbc.mismatches), dbc.mismatches ? "; first: " : "", dbc.first_mismatch.c_str());
    ok = ok && dbc.mismatches == 0 && (o.fd || dbc.sets > 0);
  }
  if (!cmp.truth.empty()) {
    const double nc = static_cast<double>(cmp.n > 0 ? cmp.n : 1);
    const Vec3 rms = (cmp.att_sq / nc).cwiseSqrt();
    const Vec3 prms = (cmp.predict_att_sq / static_cast<double>(cmp.n_predict > 0 ? cmp.n_predict : 1)).cwiseSqrt();
    std::printf("can-decode: truth: %llu sets compared (%llu without a truth row); attitude RMS %.2f %.2f %.2f arcsec, "
                "max %.2f; rate RMS %.2f arcsec/s; %llu predicted sets: attitude RMS %.2f %.2f %.2f arcsec\n",
                u(cmp.n), u(cmp.unmatched), rms.x(), rms.y(), rms.z(), cmp.worst_att, std::sqrt(cmp.rate_sq / nc), u(cmp.n_predict),
                prms.x(), prms.y(), prms.z());
    ok = ok && cmp.n > 0;
  }
  return ok;
}

}  // namespace

int run_can_decode_command(const CanDecodeOptions& o) {
  std::ifstream in(o.path);
  if (!in) return std::fprintf(stderr, "orientd can-decode: cannot read %s\n", o.path.c_str()), 1;
  const io::OutputCodecConfig cfg{static_cast<std::uint32_t>(o.base_id), o.fd};
  TruthComparison cmp;
  if (!o.truth_path.empty()) {
    auto t = io::read_truth_csv(o.truth_path);
    if (!t.ok()) return std::fprintf(stderr, "orientd can-decode: %s\n", t.status.message().c_str()), 1;
    cmp.truth = std::move(t.value);
  }
  const Duration fc_offset = Duration::from_seconds(o.fc_offset_s);
  DbcCrossCheck dbc;
  if (!o.dbc_path.empty()) {
    if (const Status s = io::load_dbc(o.dbc_path, dbc.dbc); !s) return std::fprintf(stderr, "orientd can-decode: %s\n", s.message().c_str()), 1;
  }
  const bool dbc_check = !dbc.dbc.empty() && !o.fd;  // the DBC describes the classic frames
  double first_t = -1;
  SetCollector out;
  out.base = cfg.base_id;
  out.per_set = o.fd ? 1 : io::kOutputClassicFrames;
  out.decode = [&](const std::vector<io::CanFrame>& frames, double t, int& counter) {
    const auto d = io::decode_output(frames, cfg);
    if (!d) return false;
    counter = d->counter;
    if (dbc_check)
      dbc.check(frames, counter, output_signals(d->output), 1e-6,
                {{"ORIENTD_RATE_XY.OmegaX", 1e-3}, {"ORIENTD_RATE_XY.OmegaY", 1e-3}, {"ORIENTD_RATE_Z_STATUS.OmegaZ", 1e-3}});
    EstimatorOutput on_daemon_clock = d->output;
    if (d->output.flags & kFlagFcTime) on_daemon_clock.t = d->output.t - fc_offset;
    if (first_t < 0) first_t = t;
    const Vec3 err = t - first_t >= o.skip_s && t - first_t <= o.until_s ? cmp.add(on_daemon_clock) : Vec3::Constant(std::nan(""));
    if (o.print_sets) print_set(*d, err);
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
      if (dbc_check) dbc.check(frames, counter, housekeeping_signals(d->values), 1e-6, {});
      return true;
    };
  }
  const CaptureCounts n = read_capture(in, out, hk);
  return print_summary(o, n, out, hk, last_hk, dbc, cmp) ? 0 : 2;
}

Subcommand add_can_decode_subcommand(CLI::App& parent) {
  auto* dec = parent.add_subcommand("can-decode", "decode output sets from a candump -L capture");
  auto o = std::make_shared<CanDecodeOptions>();
  dec->add_option("file", o->path, "candump -L log")->required();
  dec->add_option("--base-id", o->base_id, "CAN ID of the first output frame")->capture_default_str();
  dec->add_flag("--fd", o->fd, "CAN FD sets");
  dec->add_flag("--print", o->print_sets, "print every decoded set");
  dec->add_option("--housekeeping-id", o->housekeeping_base_id, "also decode housekeeping sets from this base ID")
      ->check(CLI::Range(0, 0x7FF));
  dec->add_option("--truth", o->truth_path, "compare each output set with this truth.csv (a recording's, daemon clock)");
  dec->add_option("--fc-offset", o->fc_offset_s, "s: the flight computer's clock minus the daemon's (time tags after a sync)");
  dec->add_option("--skip", o->skip_s, "s: leave the first seconds of sets out of the comparison");
  dec->add_option("--until", o->until_s, "s: and every set after this many seconds");
  dec->add_option("--dbc", o->dbc_path, "decode every valid set again with this DBC (docs/orientd.dbc) and compare");
  return {dec, [o] { return run_can_decode_command(*o); }};
}

}  // namespace orientd
