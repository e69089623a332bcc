// Separating-axis tests for convex polygons.
//
#pragma once

#include <span>

#include "geometry/vec2.h"

namespace kerf {

// True only if the axis through the two centres separates a from b (`center_a`, `center_b`
// are points inside each polygon). Cheap, and it settles most pairs whose boxes overlap but
// whose polygons do not; the clip settles the rest exactly.
bool separated_along_centre_line(std::span<const Vec2> a, Vec2 center_a,
                                 std::span<const Vec2> b, Vec2 center_b);

// The full test over every face normal of both polygons: true iff they are strictly apart.
bool separated_on_any_face_axis(std::span<const Vec2> a, std::span<const Vec2> b);

// The face normal (unit, over both polygons) along which a and b overlap least, oriented from
// a towards b; `depth` receives that overlap. The classic collision-detection normal.
Vec2 minimum_penetration_axis(std::span<const Vec2> a, std::span<const Vec2> b, double* depth);

}  // namespace kerf
