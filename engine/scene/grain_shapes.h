// Grain shapes: Voronoi cells scaled to drawn sizes (docs/model.md section 5).
//
// What "size" means for a polygon. The size d of a grain is the diameter of the circle of
// equal area, d = sqrt(4 A / pi). Why this one:
//  - FEPA measures F230 and finer microgrits by sedimentation, which reports an
//    equivalent-sphere diameter; the equal-area diameter is its 2D counterpart.
//  - The dynamics reads d as the grain's depth (m = rho A d) and its stiffness scale
//    (k_n = Y d / 10): with this d, m = rho (pi / 4) d^3, the mass of the equal-area disc
//    prism, so a polygon and a disc of the same size weigh the same.
//  - It scales exactly with the polygon and needs only the area, which every grain has anyway.
// The mean caliper width (perimeter / pi for a convex polygon) would be the sieve-like choice;
// for Voronoi cells the two differ by a few percent, and it does not tie the size to the mass.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "scene/grit.h"
#include "scene/size_sampler.h"
#include "scene/voronoi.h"

namespace kerf {

// sqrt(4 A / pi): the size of a grain polygon, in the polygon's length unit.
double grain_size_of(std::span<const Vec2> polygon);
inline double grain_size_of(const ConvexPolygon& polygon) { return grain_size_of(polygon.vertices()); }

// One shape per entry of `sizes_m`: the interior cells (those not touching the rectangle, whose
// straight edges and right angles no real grain has) of a random Voronoi tessellation seeded
// by `seed`, each recentred on its centroid (so the body frame is the centroid frame) and
// scaled so that grain_size_of(shape i) == sizes_m[i]. Throws std::invalid_argument naming the
// entry for a size that is not positive and finite.
std::vector<ConvexPolygon> grain_shapes(std::span<const double> sizes_m, std::uint64_t seed,
                                        int lloyd_iterations = kDefaultLloydIterations);

struct Grains {
  std::vector<double> sizes_m;          // drawn from the distribution, in draw order
  std::vector<ConvexPolygon> shapes;    // shapes[i] has size sizes_m[i], centroid at the origin
};

// `count` sizes drawn from `sizes` within `range` (size_sampler.h) and their shapes, all from
// one seed (sizes and shapes read independent streams derived from it).
Grains grain_shapes(int count, const LognormalSize& sizes, std::uint64_t seed,
                    int lloyd_iterations = kDefaultLloydIterations, const SizeRange& range = {});

}  // namespace kerf
