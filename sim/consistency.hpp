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
