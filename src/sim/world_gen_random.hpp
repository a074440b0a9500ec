// Random draws whose values the C++ standard fixes, for the world generator: the output
// sequence of std::mt19937_64 is specified ([rand.predef]), the algorithms behind
// std::uniform_int_distribution and friends are not, so those would give another world
// under another standard library. These helpers use only the engine's raw 64-bit output.
#pragma once

#include <cassert>
#include <cstdint>
#include <random>

#include "harmex/core/seeded_random.hpp"

namespace harmex::sim::detail {

using Rng = std::mt19937_64;

/// Uniform in [lo, hi], both included (harmex/core/seeded_random.hpp: no modulo bias).
inline int uniform_int(Rng& rng, int lo, int hi) {
  assert(lo <= hi);
  const std::uint64_t n = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<std::int64_t>(uniform_below(rng, n)));
}

/// Uniform in [0, 1) from the top 53 bits: every value exact, no rounding to 1.
inline double uniform01(Rng& rng) { return uniform_unit(rng); }

/// True with probability p.
inline bool chance(Rng& rng, double p) { return uniform01(rng) < p; }

/// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): the seed of stream n of a seed, sharing
/// no structure with the seed or with the other streams.
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t n) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (n + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace harmex::sim::detail
