// Filter consistency against the simulator's truth: the normalised estimation error squared
// (NEES) of the attitude and of the rate, each per output (3 degrees of freedom, body axes)
// against the estimator's own 1σ (EstimatorOutput::sigma_*). A consistent estimator averages 3.
#pragma once

#include <string>
#include <vector>

#include "io/csv.hpp"
#include "sim/scenario.hpp"

namespace orientd::sim {

struct Consistency {
  std::size_t count = 0;       // outputs with a source and a stated uncertainty
  double attitude_nees = 0.0;  // mean over them
  double rate_nees = 0.0;
};

// Outputs in [phase.start, phase.end) from skip_until on ("all": every output).
Consistency consistency(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                        const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until);

}  // namespace orientd::sim
