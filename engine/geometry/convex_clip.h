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

// `b_inside` is a point strictly inside b (its centroid), used when no edge of a meets b:
// b then lies inside a or apart from it. Pairs apart by a face of b end with the table; the
// others walk a and find nothing to keep. (Trying a's faces at its vertex nearest b before the
// walk made both overlapping and apart pairs slower, by 2 and 1 ns.)
ClipOutcome clip_convex(std::span<const Vec2> a, std::span<const Vec2> b, Vec2 b_inside,
                        OverlapPolygon& polygon, VertexList<kMaxOverlapVertices>& crossings);

}  // namespace kerf
