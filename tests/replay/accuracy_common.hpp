// Shared by the accuracy tests: scenarios run on the daemon's feed rule (sim::run_scenario feeds
// by pipeline/feed_rule.hpp with the shipped config's timing) and the simulator's default
// errors, which are wider than the estimator assumes (ground Λ 20″ per axis, misalignment 30″,
// scale 0.3 %, offsets 30 ″/s drifting, slowly varying tracker errors, delivery jitter, lost
// results, sample-time jitter, missing edges). Figures are per-axis RMS pooled over 5 seeds
// (the root of the seeds' mean squares), printed for docs/results.md.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "sim/consistency.hpp"
#include "sim/pooled.hpp"

namespace orientd::accuracy {

inline constexpr std::array<std::uint64_t, 5> kSeeds = {1, 2, 3, 4, 5};

using sim::Pooled;

inline void print_phase(const std::string& what, const sim::PhaseResult& p) {
  std::printf("%-40s att RMS %6.2f %6.2f %6.2f ″  rate RMS %6.2f %6.2f %6.2f ″/s  predict %5.1f%%  M %4.1f\n", what.c_str(),
              p.attitude_arcsec.rms[0], p.attitude_arcsec.rms[1], p.attitude_arcsec.rms[2], p.rate_arcsec_s.rms[0],
              p.rate_arcsec_s.rms[1], p.rate_arcsec_s.rms[2],
              100.0 * static_cast<double>(p.source_counts[1]) / static_cast<double>(p.count ? p.count : 1), p.mean_window);
}

// Runs `make(seed)` for every seed, evaluates `phase` from `skip_s` on, and pools the seeds.
inline Pooled pooled(const std::string& what, const std::function<sim::ScenarioSpec(std::uint64_t)>& make,
                     const std::string& phase, double skip_s,
                     const std::function<void(const sim::ScenarioRun&)>& check = {}) {
  std::size_t k = 0;
  const Pooled out = sim::run_pooled({kSeeds.begin(), kSeeds.end()}, make, phase, skip_s, [&](const sim::ScenarioRun& r) {
    const auto seed = kSeeds[k++];
    const auto& p = sim::find_phase(r.eval, phase);
    EXPECT_GT(p.count, 0u) << what << " seed " << seed << ": phase " << phase << " is empty";
    EXPECT_EQ(r.eval.non_finite, 0u) << what << " seed " << seed;
    print_phase(what + " seed " + std::to_string(seed), p);
    if (check) check(r);
  });
  std::printf("%-40s att RMS %6.2f %6.2f %6.2f ″  rate RMS %6.2f %6.2f %6.2f ″/s  (5 seeds pooled)\n",
              (what + " POOLED").c_str(), out.attitude_arcsec[0], out.attitude_arcsec[1], out.attitude_arcsec[2],
              out.rate_arcsec_s[0], out.rate_arcsec_s[1], out.rate_arcsec_s[2]);
  return out;
}

// The estimator's stated 1σ against its errors over the seeds' runs: the NEES of attitude and
// rate (3 degrees of freedom each) averaged over the runs, for a check after pooling.
struct NeesPool {
  double attitude = 0.0, rate = 0.0;
  int runs = 0;
  std::function<void(const sim::ScenarioRun&)> collect(const std::string& phase, double skip_s) {
    return [this, phase, skip_s](const sim::ScenarioRun& r) {
      const auto c = sim::consistency(r.data.truth, r.outputs, r.data.phases, phase, Timestamp{} + Duration::from_seconds(skip_s));
      EXPECT_GT(c.count, 100u) << "outputs with a stated 1 sigma";
      attitude += c.attitude_nees, rate += c.rate_nees, ++runs;
    };
  }
  // Each mean within [0.5, 2] × its 3 degrees of freedom.
  void expect_consistent(const std::string& what) const {
    ASSERT_GT(runs, 0) << what;
    const double a = attitude / runs, w = rate / runs;
    std::printf("%-40s NEES attitude %5.2f rate %5.2f (mean of %d runs)\n", what.c_str(), a, w, runs);
    EXPECT_GE(a, 1.5) << what;
    EXPECT_LE(a, 6.0) << what;
    EXPECT_GE(w, 1.5) << what;
    EXPECT_LE(w, 6.0) << what;
  }
};

// The output's effective lag over a slew's coast (constant rate; sim::effective_lag), averaged
// over the seeds' runs: the time tag is exact when it is within ±0.5 ms.
struct LagPool {
  double sum_s = 0.0;
  int runs = 0;
  void add(const sim::ScenarioRun& r) {
    const auto l = sim::effective_lag(r.data.truth, r.outputs, r.data.phases, "coast", Timestamp{});
    EXPECT_GT(l.count, 100u) << "outputs in the coast";
    sum_s += l.lag_s, ++runs;
  }
  void expect_exact(const std::string& what) const {
    ASSERT_GT(runs, 0) << what;
    const double lag_ms = 1e3 * sum_s / runs;
    std::printf("%-40s effective lag %.3f ms over the coast (mean of %d runs)\n", what.c_str(), lag_ms, runs);
    EXPECT_LE(std::fabs(lag_ms), 0.5) << what;
  }
};

// Per-axis RMS pooled over seeds (root of the mean of their squares), and one phase's attitude RMS.
struct RmsPool {
  Vec3 sum2 = Vec3::Zero();
  int n = 0;
  void add(const Vec3& rms) { sum2 += rms.cwiseAbs2(), ++n; }
  Vec3 rms() const { return (sum2 / n).cwiseSqrt(); }
};

inline Vec3 rms_of(const sim::PhaseResult& p) {
  return Vec3(p.attitude_arcsec.rms[0], p.attitude_arcsec.rms[1], p.attitude_arcsec.rms[2]);
}

inline void expect_within(const Vec3& v, double bound, const std::string& what) {
  for (int a = 0; a < 3; ++a) EXPECT_LE(v[a], bound) << what << " axis " << a;
}

// The accuracy tests' scenarios run the joint kind (the paper's estimator, whose mechanisms
// these tests check: M, window restarts, condition (4), offset steps); the shipped default is the
// kalman kind, which accuracy_kalman_test runs on the same scenarios.
inline sim::ScenarioSpec orbital(std::uint64_t seed, double duration_s = 1800) {
  sim::ScenarioSpec s;
  s.base_config.kind = "joint";
  s.motion = "orbital";
  s.duration_s = duration_s;
  s.seed = seed;
  return s;
}

// 30 min of orbital flight for `kind`, the trackers' slow error set to `lf_arcsec` (the config
// still says tracker.slow_sigma 1″).
inline sim::ScenarioSpec orbital_slow_error(std::uint64_t seed, const char* kind, double lf_arcsec) {
  auto s = orbital(seed, 1800);
  s.base_config.kind = kind;
  s.tracker_lf_sigma_arcsec = lf_arcsec;
  return s;
}

}  // namespace orientd::accuracy
