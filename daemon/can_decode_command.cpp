#include "daemon/can_decode_command.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/can_frame.hpp"
#include "io/csv.hpp"
#include "io/output_codec.hpp"

namespace orientd {

int run_can_decode_command(const std::string& path, int base_id, bool fd, bool print_sets) {
  std::ifstream in(path);
  if (!in) return std::fprintf(stderr, "orientd can-decode: cannot read %s\n", path.c_str()), 1;
  const io::OutputCodecConfig cfg{static_cast<std::uint32_t>(base_id), fd};
  const std::size_t per_set = fd ? 1 : io::kOutputClassicFrames;
  std::vector<io::CanFrame> pending;
  std::vector<double> set_times;
  std::uint64_t lines = 0, unparsed = 0, other_ids = 0, valid = 0, invalid = 0, gaps = 0, cut = 0;
  bool seen_set = false;  // a short set before any other was cut by the capture's start
  int last_counter = -1;
  std::string line;
  double t = 0;
  auto flush = [&](bool at_end) {
    if (pending.empty()) return;
    const bool first = !seen_set;
    seen_set = true;
    // A capture starts and stops at arbitrary instants: a short set at either edge is cut, not
    // damaged. Anywhere else a short set means lost frames.
    if (pending.size() < per_set && (first || at_end)) {
      ++cut;
      pending.clear();
      return;
    }
    const auto d = pending.size() == per_set ? io::decode_output(pending, cfg) : std::nullopt;
    if (d) {
      ++valid;
      set_times.push_back(t);
      if (last_counter >= 0 && d->counter != static_cast<std::uint8_t>(last_counter + 1)) ++gaps;
      last_counter = d->counter;
      if (print_sets)
        std::printf("set %3u t_j %s flags 0x%02X source %s M %d q [%.9f %.9f %.9f %.9f] w [%.3f %.3f %.3f] arcsec/s\n", d->counter,
                    io::format_seconds(d->output.t).c_str(), d->output.flags & 0xFFu, to_string(d->output.source), d->output.window,
                    d->output.q_inertial_from_body.w(), d->output.q_inertial_from_body.x(), d->output.q_inertial_from_body.y(),
                    d->output.q_inertial_from_body.z(), d->output.omega_body_rad_s.x() / kRadPerArcsec,
                    d->output.omega_body_rad_s.y() / kRadPerArcsec, d->output.omega_body_rad_s.z() / kRadPerArcsec);
    } else {
      ++invalid;
    }
    pending.clear();
  };
  while (std::getline(in, line)) {
    ++lines;
    std::istringstream ls(line);
    std::string ts, iface, text;
    io::CanFrame f;
    if (!(ls >> ts >> iface >> text) || ts.size() < 3 || !io::parse_can_text(text, f)) {
      ++unparsed;
      continue;
    }
    if (f.id < cfg.base_id || f.id >= cfg.base_id + per_set) {
      ++other_ids;
      continue;
    }
    // A new set starts at a different counter or when the set is full.
    if (!pending.empty() && (pending.front().data[0] != f.data[0] || pending.size() == per_set)) flush(false);
    t = std::atof(ts.c_str() + 1);
    pending.push_back(f);
  }
  flush(true);
  double mean_ms = 0, max_ms = 0;
  for (std::size_t i = 1; i < set_times.size(); ++i) {
    const double dt = (set_times[i] - set_times[i - 1]) * 1e3;
    mean_ms += dt;
    max_ms = std::max(max_ms, dt);
  }
  if (set_times.size() > 1) mean_ms /= static_cast<double>(set_times.size() - 1);
  std::printf("can-decode: %llu lines, %llu output sets valid, %llu invalid or incomplete, %llu cut at the capture's edges, "
              "%llu counter gaps, %llu other IDs, %llu unparsed; set interval mean %.1f ms, max %.1f ms\n",
              static_cast<unsigned long long>(lines), static_cast<unsigned long long>(valid),
              static_cast<unsigned long long>(invalid), static_cast<unsigned long long>(cut),
              static_cast<unsigned long long>(gaps),
              static_cast<unsigned long long>(other_ids), static_cast<unsigned long long>(unparsed), mean_ms, max_ms);
  return valid > 0 && invalid == 0 ? 0 : 2;
}

}  // namespace orientd
