// Random draws that give the same numbers on every machine for a given seed.
// std::mt19937_64's output sequence is fixed by the standard, but the std:: distributions
// are not (each library maps the bits its own way), so a seeded figure would change with the
// compiler. These map the engine's bits to a range the same way everywhere.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace harmex {

/// A uniform integer in [0, n) (n > 0) by rejection: no modulo bias.
inline std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;  // a multiple of n
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

/// A uniform double in [0, 1) from the top 53 bits.
inline double uniform_unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

/// A seed for one named stream of draws (a world's starts, a table's bootstrap): the
/// FNV-1a hash of the name mixed with the user's seed, so streams differ by name and each
/// stays the same when another is added.
inline std::uint64_t stream_seed(std::uint64_t seed, std::string_view name) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  // splitmix64's finaliser spreads the seed's bits over the whole word.
  std::uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace harmex
