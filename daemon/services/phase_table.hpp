// The error against the simulated truth per phase of a simulated run: start-up, steady pointing,
// the manoeuvre and its three parts, and after it, each beside the paper's figure for that kind of
// motion. `orientd run` prints it at the end, so that a run shows the estimator's modes as numbers
// rather than as one whole-run RMS that mixes start-up into everything.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/quat.hpp"
#include "pipeline/time.hpp"
#include "sim/scenario.hpp"

namespace orientd {

class PhaseTable {
 public:
  // How long the start-up row lasts: the rate sensors' offsets and the predictor's first M0
  // epochs settle in about 15 s with the shipped config; 30 s keeps the "steady" row clear of it.
  static constexpr double kStartup_s = 30.0;

  PhaseTable() = default;
  // `phases`: the simulator's named intervals on the run's timeline; the run is [t0, t0 + run).
  PhaseTable(const std::vector<sim::Phase>& phases, Timestamp t0, Duration run);

  // One compared output at time t: attitude error per axis (″) and rate error per axis (″/s).
  void add(Timestamp t, const Vec3& att_arcsec, const Vec3& rate_arcsec_s);
  // The table as "# " lines; "" when no row has an output.
  std::string render() const;

  struct Row {
    std::string name;
    const char* paper;  // the paper's figure for this kind of motion ("—": none)
    Timestamp start, end;  // [start, end)
    Vec3 att_sq = Vec3::Zero(), rate_sq = Vec3::Zero();
    std::uint64_t n = 0;
  };
  const std::vector<Row>& rows() const { return rows_; }

 private:
  Timestamp t0_;
  std::vector<Row> rows_;
};

}  // namespace orientd
