// Internal: the pseudo-random numbers of simulations and Monte Carlo runs, the same on every
// platform and standard library (std::normal_distribution is not): xoshiro256** seeded by
// SplitMix64 (Blackman & Vigna 2018), uniform doubles from the top 53 bits, normal deviates by
// the Box-Muller transform (both values of a pair used).
#pragma once

#include <cmath>
#include <cstdint>

namespace fdi::detail {

inline std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The seed of run r of a Monte Carlo study with seed s: independent streams per run, so the
// result does not depend on how runs are spread over threads.
inline std::uint64_t run_seed(std::uint64_t s, std::uint64_t r) {
  std::uint64_t x = s ^ (0xd1b54a32d192ed03ULL * (r + 1));
  return splitmix64(x);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) {
    for (auto& w : s_) w = splitmix64(seed);
  }
  std::uint64_t next() {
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
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal.
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925286766559 * u2;
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace fdi::detail
