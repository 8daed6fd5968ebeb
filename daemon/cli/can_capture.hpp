// The pieces of `orientd can-decode` (daemon/cli/can_decode_command.hpp): frames grouped into
// sets by counter, each decoded set compared with a truth file, and the DBC's reading of a set
// checked against the codec's.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/can_frame.hpp"
#include "io/csv.hpp"
#include "io/dbc.hpp"
#include "io/housekeeping_codec.hpp"
#include "pipeline/samples.hpp"

namespace orientd {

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

// The signals of an output set and of a housekeeping set as the DBC names them, with the values
// the codec decoded.
using SignalValues = std::vector<std::pair<std::string, double>>;
SignalValues output_signals(const EstimatorOutput& x);
SignalValues housekeeping_signals(const io::HousekeepingValues& h);

}  // namespace orientd
