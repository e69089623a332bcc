// The fragment an indentation event removes (docs/model.md section 4): "of length 2 lc along the
// surface around the contact point and depth hc below it".
//
// Shape, a choice: a rectangle aligned with the local surface, in the frame of the contact
// point c with the outward surface normal n and the tangent t = (n.y, -n.x) (n rotated by
// -90 degrees, so that t, n is right-handed):
//     along t:  [-a, +a]   a = the fragment's half-length (lc, or lc / 2: LateralLengthMeaning)
//     along n:  [-hc, +clearance]
// The part above the contact point is there because c (the centroid of the grain-surface
// overlap) lies slightly inside the surface: without it, the thin layer of surface between c and
// the free surface (the overlap zone, ~0.1 um at F_crit) would stay behind as a sliver above
// the hole. It also takes away any surface above c within the footprint (the chip is all the
// material above the lateral crack), up to clearance; by default clearance = hc.
//
// Vertex order, which cut_surface relies on: bottom-left, bottom-right, top-right, top-left
// (counter-clockwise), so edge 0 is the bottom (the crack) and is cut first; see surface_cut.h.
#pragma once

#include "kerf/geometry/polygon.h"
#include "kerf/geometry/vec2.h"
#include "physics/fracture/indentation.h"

namespace kerf {

// A convex polygon given relative to an origin in the world (the contact point), so that a
// micrometre fragment on a 500 um window keeps its digits (docs/model.md section 9).
struct Fragment {
  Vec2 origin;          // world, m
  ConvexPolygon shape;  // relative to origin, m, counter-clockwise

  ConvexPolygon world_polygon() const { return shape.translated(origin); }
};

struct FragmentParameters {
  // How far the fragment reaches above the contact point, in units of its depth hc.
  double clearance_factor = 1.0;
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_fragment_parameters(const FragmentParameters& p);

// The rectangle above, for a given half-length, depth and clearance (m). surface_normal points
// out of the surface (towards the grain) and need not be unit. Throws std::invalid_argument on
// a non-finite point, a zero or non-finite normal, half_length or depth <= 0, clearance < 0.
Fragment rectangular_fragment(Vec2 contact_point, Vec2 surface_normal, double half_length, double depth,
                              double clearance);

// The fragment of an event of peak normal force FN: half-length fragment_half_length(FN),
// depth hc = lateral_crack_depth(FN), clearance clearance_factor * hc.
Fragment indentation_fragment(Vec2 contact_point, Vec2 surface_normal, double normal_force,
                              const IndentationParameters& indentation = {},
                              const FragmentParameters& fragment = {});

}  // namespace kerf
