// Filter consistency against the simulator's truth: the normalised estimation error squared
// (NEES) of the attitude and of the rate, each per output (3 degrees of freedom, body axes)
// against the estimator's own 1σ (EstimatorOutput::sigma_*). A consistent estimator averages 3.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "sim/scenario.hpp"

namespace orientd::sim {

// Calls f(truth row, output) for each output with a source, in [phase.start, phase.end) (a
// phase not in `phases`, e.g. "all": every output) from skip_until on, whose time tag has a truth
// row. Both vectors in time order.
template <class F>
void for_each_matched(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                      const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until, F&& f) {
  Timestamp start = Timestamp::from_ns(std::numeric_limits<std::int64_t>::min());
  Timestamp end = Timestamp::from_ns(std::numeric_limits<std::int64_t>::max());
  for (const auto& p : phases)
    if (p.name == phase) start = p.start, end = p.end;
  std::size_t ti = 0;
  for (const auto& o : outputs) {
    while (ti < truth.size() && truth[ti].t < o.t) ++ti;
    if (ti == truth.size()) break;
    if (truth[ti].t != o.t || o.source == OutputSource::kNone || o.t < skip_until || o.t < start || o.t >= end) continue;
    f(truth[ti], o);
  }
}

struct Consistency {
  std::size_t count = 0;       // outputs with a source and a stated uncertainty
  double attitude_nees = 0.0;  // mean over them
  double rate_nees = 0.0;
};

// The output's effective lag: the τ for which the attitude error best reads as the truth τ
// seconds earlier, error ≈ −ω·τ (body frame), by least squares over the outputs with a source:
// τ = −Σ e·ω / Σ |ω|². Positive: the output is late; it only means something while the body
// turns (a slew), and it is 0 when it does not. Also gives the regression's standard error.
struct Lag {
  std::size_t count = 0;
  double lag_s = 0.0;
  double standard_error_s = 0.0;
};
Lag effective_lag(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                  const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until);

// Outputs in [phase.start, phase.end) from skip_until on ("all": every output).
Consistency consistency(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                        const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until);

}  // namespace orientd::sim
