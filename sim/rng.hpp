// Seeded, platform-independent random numbers for the simulator: xoshiro256** seeded through
// splitmix64, and normal deviates by the polar method. std::normal_distribution is not used
// because its algorithm differs between standard libraries, and scenarios must be reproducible.
#pragma once

#include <cmath>
#include <cstdint>

#include "pipeline/quat.hpp"

namespace orientd::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Three draws in X, Y, Z order. (Never write Vec3(rng.normal(), rng.normal(), rng.normal()):
// the order in which function arguments are evaluated is unspecified, so such a line gives
// different scenarios with different compilers.)
inline Vec3 normal_vec3(Rng& r) {
  const double x = r.normal();
  const double y = r.normal();
  const double z = r.normal();
  return Vec3(x, y, z);
}
inline Vec3 uniform_vec3(Rng& r, double lo, double hi) {
  const double x = r.uniform(lo, hi);
  const double y = r.uniform(lo, hi);
  const double z = r.uniform(lo, hi);
  return Vec3(x, y, z);
}

}  // namespace orientd::sim
