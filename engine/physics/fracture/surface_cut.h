// Removing a fragment from the surface (docs/model.md section 4): each surface polygon the
// fragment cuts is replaced by the convex pieces of (polygon minus fragment).
//
// The difference P - F of two convex polygons, as a convex decomposition: with H_1..H_m the
// inner half-planes of F's edges in order,
//     piece k = P ∩ H_1 ∩ ... ∩ H_(k-1) ∩ not H_k,     P ∩ F = P ∩ H_1 ∩ ... ∩ H_m,
// so P is split by the line of edge 1, the inner part by the line of edge 2, and so on: up to
// m pieces, disjoint, and together with P ∩ F they tile P exactly. Each split computes every
// crossing point once and gives it to both sides, and computes it from the edge's endpoints in
// a fixed (lexicographic) order, so that two polygons sharing an edge get the same point: the
// pieces of one polygon, of neighbours, and the removed part meet without gaps or overlaps
// (where the neighbours share the whole edge; at a T-junction left by earlier cuts the two
// points differ by rounding: over 3000 random events the largest area two polygons shared was
// 4e-24 m^2). A vertex within 1e-12 of the fragment's size of a cutting line counts as on it
// (one tolerance per event, so neighbours classify a shared vertex alike): it goes to both
// sides, and no crossing point is made a rounding error away from it.
// The order matters for the shapes: rectangular_fragment puts its bottom edge (the crack)
// first, so a fragment in a flat surface leaves one wide piece below the crack and two
// shoulders, rather than two tall columns.
//
// Precision (docs/model.md section 9): all splitting is done in coordinates relative to the
// fragment's origin (the contact point). Vertices of the input polygon keep their exact world
// coordinates in the pieces (they are carried by index, not by a round trip through the local
// frame), so untouched neighbours still match them bit for bit; only new crossing points are
// rounded, once, into the world frame.
//
// Clean-up of each piece, in the world frame where the result will be checked:
//   - a vertex within 1e-11 of the piece's extent of its neighbour, or whose turn has a sine
//     below 1e-9 (collinear, or reflex by rounding), is removed; both only shrink a convex
//     piece (up to rounding), so no overlap is created, and the area lost is counted;
//   - a piece left with fewer than 3 vertices or with an area below `sliver_area` is dropped,
//     its area counted as removed (a sliver is material the event broke off);
//   - a piece of more than 16 vertices (a 16-gon split by up to m lines) is split along a
//     diagonal until every part has at most 16;
//   - pieces are not merged into fewer polygons: a notch in a flat surface already needs the
//     three pieces this gives, and the surface keeps whatever pieces earlier events left.
// Every returned polygon passes convex_polygon_defect; a piece that would not (none is known;
// it would be a bug) is dropped, counted in `invalid_pieces`, and its area counted as removed.
//
// The books: removed_area = fragment_area + dropped_area equals the surface area before minus
// after, to rounding.
//
// Cost: O(number of surface polygons) per event (bounding-box reject, and the new surface is
// a copy): ~0.3 ms with 2400 polygons. Random events grow the count by ~0.65 polygons each
// (20 rectangles became ~1900 after 3000 events, removing ~56 % of a 100 um deep surface).
//
// Periodic windows: the cut knows nothing of them. A fragment that straddles the seam must be
// cut twice by the caller, once as is and once shifted by the window length.
#pragma once

#include <span>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "physics/fracture/fragment.h"

namespace kerf {

struct SurfaceCutParameters {
  // Pieces smaller than this are dropped (and counted as removed), m^2. The default,
  // 1e-4 um^2 (a 10 nm square), is ~1e-5 of a fragment at F_crit (2.7 um^2).
  double sliver_area = 1e-16;
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_surface_cut_parameters(const SurfaceCutParameters& p);

struct SurfaceCut {
  // The new surface: untouched polygons unchanged and in their order, each cut polygon
  // replaced in place by its pieces (none if the fragment covered it).
  std::vector<ConvexPolygon> surface;
  std::vector<int> parent;  // for each polygon of `surface`, the index of the input polygon it came from
  // P ∩ F of every cut polygon, world frame, for display (cleaned like the pieces; a part that
  // cleans away to nothing is left out here but still counted in fragment_area).
  std::vector<ConvexPolygon> removed_region;
  double removed_area = 0.0;   // m^2: fragment_area + dropped_area
  double fragment_area = 0.0;  // m^2: sum of the areas of P ∩ F, before clean-up
  double dropped_area = 0.0;   // m^2: slivers and clean-up of the pieces
  int cut_polygons = 0;        // input polygons that the fragment cut or covered
  int covered_polygons = 0;    // of those, removed whole
  int dropped_pieces = 0;      // slivers (and invalid pieces)
  int invalid_pieces = 0;      // pieces dropped because they failed convex_polygon_defect (a bug)
};

// `surface` in the world frame. Throws std::invalid_argument for bad parameters, a bad
// fragment (not finite, not a convex counter-clockwise polygon), and for any surface polygon
// with fewer than 3 vertices or, among those whose bounding box meets the fragment's, any
// that is not a valid convex polygon (the message names its index and the defect). Polygons
// away from the fragment are passed through unexamined.
SurfaceCut cut_surface(std::span<const ConvexPolygon> surface, const Fragment& fragment,
                       const SurfaceCutParameters& parameters = {});

}  // namespace kerf
