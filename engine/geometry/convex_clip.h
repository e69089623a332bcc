// The intersection of two convex polygons in general position, from one table of side values.
//
// The table holds the side of every vertex of `a` to the line of every edge of `b`. From it
// follow, with no further geometry: which vertices of a lie inside b; for every edge of a, the
// stretch of it inside b (Cyrus-Beck: the last line it enters by, the first it leaves by), and
// so the points where the boundaries cross; and, between a point where a leaves b and the next
// where it enters again, the run of b's vertices that bounds the overlap there. Those are b's
// own vertices, not re-interpolated ones.
//
// Unlike the Sutherland-Hodgman clip (m passes, each rebuilding the clipped polygon), this
// walks a once and only reads the side table where a line actually cuts an edge. It gives up
// on the input it is not sure of (kUnsure), and the caller then uses the Sutherland-Hodgman clip,
// which is exact for such input:
//   - a vertex of a exactly on a line of b (shared edges, a vertex on an edge, touching), or an
//     edge of a that enters and leaves b at one point (through b's corner);
//   - a run of b's vertices that the walk would emit but which are not all inside a: rounding
//     can pick the wrong one of two lines that a crosses within an ulp of b's corner.
#pragma once

#include <span>

#include "geometry/sutherland_hodgman.h"

namespace kerf {

enum class ClipOutcome {
  kDone,    // `polygon` is a ∩ b (empty if apart) and `crossings` where the boundaries cross
  kUnsure,  // degenerate or ambiguous input: nothing written is meaningful
};

// `a_inside` and `b_inside` are points strictly inside a and b (their centroids). When no
// vertex of a is inside b, the two faces of a at its vertex farthest towards b_inside are
// tried as separating axes (together with b's faces, which the side table tries for free,
// they settle nearly every pair that is apart); and when no edge of a meets b, b lies inside
// a exactly when b_inside does.
ClipOutcome clip_convex(std::span<const Vec2> a, Vec2 a_inside, std::span<const Vec2> b, Vec2 b_inside,
                        OverlapPolygon& polygon, VertexList<kMaxOverlapVertices>& crossings);

}  // namespace kerf
