#include "sim/consistency.hpp"

#include <limits>

namespace orientd::sim {

Consistency consistency(const std::vector<io::TruthSample>& truth, const std::vector<EstimatorOutput>& outputs,
                        const std::vector<Phase>& phases, const std::string& phase, Timestamp skip_until) {
  Timestamp start = Timestamp::from_ns(std::numeric_limits<std::int64_t>::min());
  Timestamp end = Timestamp::from_ns(std::numeric_limits<std::int64_t>::max());
  for (const auto& p : phases)
    if (p.name == phase) start = p.start, end = p.end;
  Consistency c;
  std::size_t ti = 0;
  for (const auto& o : outputs) {
    while (ti < truth.size() && truth[ti].t < o.t) ++ti;
    if (ti == truth.size()) break;
    if (truth[ti].t != o.t || o.source == OutputSource::kNone || o.t < skip_until || o.t < start || o.t >= end) continue;
    if (!(o.sigma_attitude_rad.minCoeff() > 0.0) || !(o.sigma_rate_rad_s.minCoeff() > 0.0)) continue;
    const Vec3 e_att = error_rotvec(truth[ti].q_inertial_from_body, o.q_inertial_from_body);
    const Vec3 e_rate = o.omega_body_rad_s - truth[ti].omega_body_rad_s;
    c.attitude_nees += e_att.cwiseQuotient(o.sigma_attitude_rad).squaredNorm();
    c.rate_nees += e_rate.cwiseQuotient(o.sigma_rate_rad_s).squaredNorm();
    ++c.count;
  }
  if (c.count > 0) {
    c.attitude_nees /= static_cast<double>(c.count);
    c.rate_nees /= static_cast<double>(c.count);
  }
  return c;
}

}  // namespace orientd::sim
