#include "sim/pooled.hpp"

namespace orientd::sim {

Pooled run_pooled(const std::vector<std::uint64_t>& seeds, const std::function<ScenarioSpec(std::uint64_t)>& make,
                  const std::string& phase, double skip_s, const std::function<void(const ScenarioRun&)>& on_run) {
  Pooled out;
  for (const auto seed : seeds) {
    const auto r = run_scenario(make(seed), skip_s);
    const auto& p = find_phase(r.eval, phase);
    if (on_run) on_run(r);
    for (int a = 0; a < 3; ++a) {
      out.attitude_arcsec[a] += p.attitude_arcsec.rms[a] * p.attitude_arcsec.rms[a];
      out.rate_arcsec_s[a] += p.rate_arcsec_s.rms[a] * p.rate_arcsec_s.rms[a];
    }
    out.per_seed.push_back(p);
  }
  if (!seeds.empty()) {
    out.attitude_arcsec = (out.attitude_arcsec / static_cast<double>(seeds.size())).cwiseSqrt();
    out.rate_arcsec_s = (out.rate_arcsec_s / static_cast<double>(seeds.size())).cwiseSqrt();
  }
  return out;
}

}  // namespace orientd::sim
