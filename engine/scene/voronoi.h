// Random Voronoi tessellations of a rectangle: the grain shapes of docs/model.md section 5
// ("cells of a random Voronoi tessellation, almost equal-sized convex polygons").
//
// Method: each site's cell is the rectangle clipped by the perpendicular-bisector half-plane
// of the other sites, nearest first, until the cell is provably final: a site farther than
// twice the cell's farthest vertex from its own site has its bisector beyond every vertex.
// Each new vertex is computed from the lines that meet there (the circumcentre of three sites,
// or a bisector's point on a side of the box), not interpolated along the clipped edge, so the
// cells that share a vertex hold the same coordinates for it and tile the box without
// overlapping slivers of rounding.
// O(N^2 log N) for N sites (a sort per site): meant for the tens to thousands of grains of a
// scene, and simple enough to trust. Lloyd relaxation (each site moved to its cell's centroid,
// then the cells recomputed) evens out the cell areas.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kerf/geometry/aabb.h"
#include "kerf/geometry/polygon.h"
#include "kerf/geometry/vec2.h"

namespace kerf {

inline constexpr int kDefaultLloydIterations = 2;

// The Voronoi cells of `sites` inside `box`, cell i belonging to sites[i]: counter-clockwise,
// with near-coincident and collinear vertices removed, of any vertex count. Throws
// std::invalid_argument for an empty or non-finite box, a site outside it, or two equal sites.
std::vector<std::vector<Vec2>> voronoi_cell_vertices(const Aabb& box, std::span<const Vec2> sites);

struct VoronoiTessellation {
  Aabb box;
  std::vector<Vec2> sites;           // after relaxation: the sites the cells belong to
  std::vector<ConvexPolygon> cells;  // cells[i] belongs to sites[i]
};

// `count` sites uniform in `box` from std::mt19937_64(seed), relaxed by `lloyd_iterations`
// Lloyd steps. Every cell passes convex_polygon_defect (3..16 vertices). Should a cell fail
// (more than 16 vertices, or a degenerate sliver: not seen once in 720,000 cells of 6,000
// tessellations, whose largest cell had 13 vertices), the whole set of sites is drawn again
// from the same engine, so the result is still a function of the seed alone.
// Throws std::invalid_argument for count < 1, lloyd_iterations < 0 or a bad box.
VoronoiTessellation random_voronoi(const Aabb& box, int count, std::uint64_t seed,
                                   int lloyd_iterations = kDefaultLloydIterations);

}  // namespace kerf
