#include "sim/consistency.hpp"

#include <cmath>
#include <limits>
#include <algorithm>

namespace orientd::sim {

Lag effective_lag(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                  const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until) {
  // Sums for the least squares and its residual in closed form: Σ|e + ω·τ|² = Σ|e|² + 2τ Σ e·ω + τ² Σ|ω|².
  double sum_ee = 0.0, sum_ew = 0.0, sum_ww = 0.0;
  Lag l;
  for_each_matched(truth, outputs, phases, phase, skip_until, [&](const io::TruthSample& tr, const EstimatorOutput& o) {
    const Vec3 e = error_rotvec(tr.q_inertial_from_body, o.q_inertial_from_body);
    sum_ee += e.squaredNorm();
    sum_ew += e.dot(tr.omega_body_rad_s);
    sum_ww += tr.omega_body_rad_s.squaredNorm();
    ++l.count;
  });
  if (l.count < 2 || !(sum_ww > 0.0)) return l;
  l.lag_s = -sum_ew / sum_ww;
  const double rss = std::max(0.0, sum_ee + 2.0 * l.lag_s * sum_ew + l.lag_s * l.lag_s * sum_ww);
  const double dof = 3.0 * static_cast<double>(l.count) - 1.0;
  l.standard_error_s = std::sqrt(rss / dof / sum_ww);
  return l;
}

Consistency consistency(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                        const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until) {
  Consistency c;
  for_each_matched(truth, outputs, phases, phase, skip_until, [&](const io::TruthSample& tr, const EstimatorOutput& o) {
    if (!(o.sigma_attitude_rad.minCoeff() > 0.0) || !(o.sigma_rate_rad_s.minCoeff() > 0.0)) return;
    const Vec3 e_att = error_rotvec(tr.q_inertial_from_body, o.q_inertial_from_body);
    const Vec3 e_rate = o.omega_body_rad_s - tr.omega_body_rad_s;
    c.attitude_nees += e_att.cwiseQuotient(o.sigma_attitude_rad).squaredNorm();
    c.rate_nees += e_rate.cwiseQuotient(o.sigma_rate_rad_s).squaredNorm();
    ++c.count;
  });
  if (c.count > 0) {
    c.attitude_nees /= static_cast<double>(c.count);
    c.rate_nees /= static_cast<double>(c.count);
  }
  return c;
}

}  // namespace orientd::sim
