#pragma once
/// @file Random variates used by the world, written out so that their results are the
/// same on every standard library (std::*_distribution are implementation-defined and
/// std::normal_distribution caches a value outside the engine, which would break
/// bitwise Save/Load). All take the generator explicitly.

#include <cmath>
#include <cstdint>
#include <random>

namespace ecodrive {

/// SplitMix64 finaliser: a bijective 64-bit mixer (Steele, Lea, Flood 2014).
inline std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Seed of stream `index` of a run seeded with `seed`. Depends only on (seed, index),
/// so env i of a batch equals the same env run alone.
inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t index) {
  return Mix64(Mix64(seed) ^ Mix64(index + 0x632be59bd9b4e019ULL));
}

/// A tiny counter-style generator (SplitMix64) satisfying UniformRandomBitGenerator.
/// Used where a reproducible stream is derived from a key on the fly (PV predictions).
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// U[0, 1) with 53 random bits.
template <class Rng>
inline double Uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// U[lo, hi).
template <class Rng>
inline double UniformReal(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}

/// Uniform integer in [0, n), 1 ≤ n < 2³¹ (multiply-shift of the top 32 bits; bias < n / 2³²).
template <class Rng>
inline int UniformIndex(Rng& rng, int n) {
  const std::uint64_t top = static_cast<std::uint64_t>(rng()) >> 32;
  return static_cast<int>((top * static_cast<std::uint64_t>(n)) >> 32);
}

/// Standard normal by the Box–Muller transform, one variate per call (no cached state).
template <class Rng>
inline double StandardNormal(Rng& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// N(0, σ²) truncated to [−b, b] (exact, by rejection). For b < σ the proposal is
/// U[−b, b] accepted with probability exp(−x²/2σ²) (acceptance ≥ 0.88); otherwise the
/// proposal is N(0, σ²) accepted when |x| ≤ b (acceptance ≥ 0.68). σ = 0 or b = 0
/// returns 0.
template <class Rng>
inline double TruncatedNormal(Rng& rng, double sigma, double bound) {
  if (sigma <= 0.0 || bound <= 0.0) return 0.0;
  if (bound < sigma) {
    const double inv = -0.5 / (sigma * sigma);
    for (;;) {
      const double x = UniformReal(rng, -bound, bound);
      if (Uniform01(rng) < std::exp(inv * x * x)) return x;
    }
  }
  for (;;) {
    const double x = sigma * StandardNormal(rng);
    if (std::abs(x) <= bound) return x;
  }
}

}  // namespace ecodrive
