#include "daemon/services/phase_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace orientd {
namespace {

// The paper's accuracy for each kind of motion (1σ per axis): attitude and rate in orbital
// pointing; attitude during a 1.5–2 °/s reorientation, and the rate there (docs/results.md).
constexpr const char* kPaperPointing = "2\", 12 \"/s";
constexpr const char* kPaperSlew = "20\", 18 \"/s";

const sim::Phase* find(const std::vector<sim::Phase>& phases, const char* name) {
  for (const auto& p : phases)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

PhaseTable::PhaseTable(const std::vector<sim::Phase>& phases, Timestamp t0, Duration run) : t0_(t0) {
  const Timestamp end = t0 + run;
  const Timestamp settled = t0 + Duration::from_seconds(kStartup_s);
  auto row = [&](std::string name, const char* paper, Timestamp a, Timestamp b) {
    a = std::max(a, t0), b = std::min(b, end);
    if (a < b) rows_.push_back({std::move(name), paper, a, b});
  };
  const sim::Phase* before = find(phases, "before");
  const Timestamp pointing_end = before ? before->end : end;
  row("start-up", "-", t0, std::min(settled, pointing_end));
  row(before ? "steady pointing" : "after start-up", before ? kPaperPointing : "-", settled, pointing_end);
  if (const sim::Phase* slew = find(phases, "slew")) row("manoeuvre", kPaperSlew, slew->start, slew->end);
  static constexpr const char* kParts[][2] = {{"accel", "  accelerating"}, {"coast", "  coasting"}, {"decel", "  decelerating"}};
  for (const auto& [sim_name, name] : kParts)
    if (const sim::Phase* p = find(phases, sim_name)) row(name, kPaperSlew, p->start, p->end);
  if (const sim::Phase* after = find(phases, "after")) row("after it", kPaperPointing, after->start, after->end);
}

void PhaseTable::add(Timestamp t, const Vec3& att_arcsec, const Vec3& rate_arcsec_s) {
  for (Row& r : rows_) {
    if (t < r.start || t >= r.end) continue;
    r.att_sq += att_arcsec.cwiseProduct(att_arcsec);
    r.rate_sq += rate_arcsec_s.cwiseProduct(rate_arcsec_s);
    ++r.n;
  }
}

std::string PhaseTable::render() const {
  if (std::none_of(rows_.begin(), rows_.end(), [](const Row& r) { return r.n > 0; })) return {};
  std::string s =
      "# error against the simulated truth per phase (RMS per axis of the outputs with a source; the paper's are 1 sigma per axis):\n"
      "#   phase             time, s    outputs   attitude X / Y / Z, \"    rate X / Y / Z, \"/s    paper\n";
  char b[256];
  for (const Row& r : rows_) {
    const double a = (r.start - t0_).to_seconds(), z = (r.end - t0_).to_seconds();
    if (r.n == 0) {
      std::snprintf(b, sizeof b, "#   %-16s %5.0f-%-5.0f %7d   (no output with a source)\n", r.name.c_str(), a, z, 0);
    } else {
      const double n = static_cast<double>(r.n);
      const Vec3 att = (r.att_sq / n).cwiseSqrt(), rate = (r.rate_sq / n).cwiseSqrt();
      std::snprintf(b, sizeof b, "#   %-16s %5.0f-%-5.0f %7llu   %6.1f / %5.1f / %5.1f   %6.1f / %5.1f / %5.1f   %s\n",
                    r.name.c_str(), a, z, static_cast<unsigned long long>(r.n), att.x(), att.y(), att.z(), rate.x(),
                    rate.y(), rate.z(), r.paper);
    }
    s += b;
  }
  return s;
}

}  // namespace orientd
