#include "scene/grain_shapes.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "scene/size_sampler.h"
#include "scene/unit_uniform.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

// Streams derived from the user's seed.
constexpr std::uint64_t kSizeStream = 0;
constexpr std::uint64_t kShapeStream = 1;

// The tessellation is of the unit square: the cells are rescaled anyway.
constexpr Aabb kUnitSquare{{0.0, 0.0}, {1.0, 1.0}};
// A vertex within this of the square's edge makes a cell a boundary cell.
constexpr double kBoundaryTolerance = 1e-12;

bool touches_boundary(const ConvexPolygon& cell) {
  for (Vec2 v : cell) {
    if (v.x - kUnitSquare.lo.x <= kBoundaryTolerance || kUnitSquare.hi.x - v.x <= kBoundaryTolerance ||
        v.y - kUnitSquare.lo.y <= kBoundaryTolerance || kUnitSquare.hi.y - v.y <= kBoundaryTolerance) {
      return true;
    }
  }
  return false;
}

// `count` interior cells, in site order. About 4 sqrt(N) of N cells touch the boundary, so
// start with that many spare sites and double until enough are interior.
std::vector<ConvexPolygon> interior_cells(int count, std::uint64_t seed, int lloyd_iterations) {
  int sites = count + 8 * static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count)))) + 16;
  while (true) {
    const VoronoiTessellation t = random_voronoi(kUnitSquare, sites, seed, lloyd_iterations);
    std::vector<ConvexPolygon> interior;
    for (const ConvexPolygon& cell : t.cells) {
      if (static_cast<int>(interior.size()) == count) break;
      if (!touches_boundary(cell)) interior.push_back(cell);
    }
    if (static_cast<int>(interior.size()) == count) return interior;
    sites *= 2;
  }
}

}  // namespace

double grain_size_of(std::span<const Vec2> polygon) {
  return std::sqrt(4.0 * signed_area(polygon) / std::numbers::pi);
}

std::vector<ConvexPolygon> grain_shapes(std::span<const double> sizes_m, std::uint64_t seed,
                                        int lloyd_iterations) {
  for (size_t i = 0; i < sizes_m.size(); ++i) {
    if (!(std::isfinite(sizes_m[i]) && sizes_m[i] > 0.0)) {
      throw std::invalid_argument("grain size " + std::to_string(i) + " = " + format_number(sizes_m[i]) +
                                  " m is not allowed; a grain size must be a positive finite length");
    }
  }
  if (sizes_m.empty()) return {};
  const std::vector<ConvexPolygon> cells =
      interior_cells(static_cast<int>(sizes_m.size()), seed, lloyd_iterations);
  std::vector<ConvexPolygon> shapes;
  shapes.reserve(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    const AreaCentroid ac = area_and_centroid(cells[i].vertices());
    const double scale = sizes_m[i] / std::sqrt(4.0 * ac.area / std::numbers::pi);
    VertexList<kMaxPolygonVertices> v;
    for (Vec2 p : cells[i]) v.push_back(scale * (p - ac.centroid));
    shapes.push_back(ConvexPolygon::trusted(v.span()));
  }
  return shapes;
}

Grains grain_shapes(int count, const LognormalSize& sizes, std::uint64_t seed, int lloyd_iterations,
                    const SizeRange& range) {
  std::mt19937_64 size_rng(derived_seed(seed, kSizeStream));
  Grains grains;
  grains.sizes_m = draw_sizes_m(sizes, count, size_rng, range);
  grains.shapes = grain_shapes(grains.sizes_m, derived_seed(seed, kShapeStream), lloyd_iterations);
  return grains;
}

}  // namespace kerf
