// The broad phase: which pairs of bodies are close enough to be worth a closer look.
//
// A uniform cell grid, O(N): small bodies are binned by their box centre into cells at least
// as large as the largest small box, and each is tested against the bodies in its own and
// the neighbouring cells (wrapping in x when the window is periodic). Large bodies (the wire,
// the surface, walls: boxes larger than a cell) are few, and are tested against everyone.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "world/periodic_window.h"

namespace kerf {

// A box by centre and half-extents, so that the periodic minimum image applies to its centre.
struct BroadBox {
  double cx = 0.0, cy = 0.0;
  double hx = 0.0, hy = 0.0;
};

// Pairs (i < j) whose boxes overlap, sorted. Pairs of two bodies that never move against each
// other (`movable[i]` and `movable[j]` both false) are left out.
std::vector<std::pair<int, int>> find_candidate_pairs(std::span<const BroadBox> boxes,
                                                      std::span<const char> movable,
                                                      const PeriodicWindow& window);

}  // namespace kerf
