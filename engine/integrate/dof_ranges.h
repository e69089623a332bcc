// The degrees of freedom an integrator steps, as runs of consecutive indices. A world's fixed
// bodies (the surface and its spare piece slots: most of the bodies of a wire-saw scene) are at
// rest with zero acceleration for ever; stepping them moves them by exactly 0, so leaving them
// out changes no result and saves most of the integration of a large, mostly static scene.
// Runs, not an index list, so that the loops over them stay contiguous and vectorise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace kerf {

struct DofRange {
  std::size_t begin = 0;
  std::size_t end = 0;  // one past the last
};
using DofRanges = std::vector<DofRange>;

// The maximal runs of `moving[k] != 0`, in order.
inline DofRanges ranges_of(std::span<const std::uint8_t> moving) {
  DofRanges out;
  for (std::size_t k = 0; k < moving.size(); ++k) {
    if (!moving[k]) continue;
    if (!out.empty() && out.back().end == k) {
      out.back().end = k + 1;
    } else {
      out.push_back({k, k + 1});
    }
  }
  return out;
}

}  // namespace kerf
