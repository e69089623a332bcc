// Uniform doubles from the raw 64-bit outputs of std::mt19937_64.
//
// std::uniform_real_distribution (and every other <random> distribution) is
// implementation-defined: libstdc++ and libc++ turn the same engine outputs into different
// numbers. The engine's outputs themselves are fixed by the standard, so building the double
// from them here keeps scenes identical across standard libraries.
#pragma once

#include <cstdint>
#include <random>

namespace kerf {

// (k + 1/2) / 2^52 with k the top 52 bits of one output: every value is exact, lies strictly
// inside (0, 1) (from 2^-53 to 1 - 2^-53, so a quantile of it is finite), and the values are
// symmetric about 1/2.
inline double uniform_open01(std::mt19937_64& rng) {
  const std::uint64_t k = rng() >> 12;
  return (static_cast<double>(k) + 0.5) * 0x1.0p-52;
}

// A seed for an independent stream derived from `seed` (SplitMix64 of seed + stream): so that
// two uses of one user seed (grain sizes, grain shapes) do not read the same engine outputs.
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in [lo, hi) (up to rounding at hi).
inline double uniform_between(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform_open01(rng);
}

}  // namespace kerf
