// Axis-aligned bounding boxes: the first, cheapest reject of a polygon pair.
#pragma once

#include <algorithm>

#include "kerf/geometry/vec2.h"

namespace kerf {

struct Aabb {
  Vec2 lo;
  Vec2 hi;

  constexpr double width() const { return hi.x - lo.x; }
  constexpr double height() const { return hi.y - lo.y; }
  constexpr Aabb expanded(double margin) const {
    return {{lo.x - margin, lo.y - margin}, {hi.x + margin, hi.y + margin}};
  }
};

// Closed boxes: touching boxes count as overlapping, so that a touching pair is examined.
constexpr bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
}

}  // namespace kerf
