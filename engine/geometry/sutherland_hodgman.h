// Sutherland-Hodgman clipping of a convex polygon by a convex polygon, O(nm): a clipped by
// the line of every edge of b in turn.
//
// Slow but robust as it stands: each pass only classifies vertices against one line and
// interpolates, so degenerate input (shared edges, a vertex on an edge, parallel edges) gives
// a correct polygon. Where a vertex lies exactly on a clipping line it is kept once, not
// duplicated, so that touching configurations report each crossing once.
#pragma once

#include <span>

#include "kerf/geometry/polygon.h"

namespace kerf {

inline constexpr int kMaxOverlapVertices = 2 * kMaxPolygonVertices;

using OverlapPolygon = VertexList<kMaxOverlapVertices + 2>;

// The intersection of two convex polygons (counter-clockwise, empty if apart) into `polygon`,
// and the points where their boundaries cross into `crossings`.
void clip_sutherland_hodgman(std::span<const Vec2> a, std::span<const Vec2> b,
                             OverlapPolygon& polygon, VertexList<kMaxOverlapVertices>& crossings);

}  // namespace kerf
