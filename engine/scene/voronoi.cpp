#include "scene/voronoi.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "scene/unit_uniform.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

// Vertices closer than this (relative to the cell's extent) are one vertex: they come from a
// bisector passing within rounding of an existing vertex (four sites on one circle, as in a
// grid). Far above rounding (1e-16), far below any real Voronoi edge of random sites, and above
// convex_polygon_defect's 1e-12 so that the result passes it.
constexpr double kMergeRelative = 1e-10;
// A vertex whose turn has |sin| below this is on a straight edge and is dropped; stricter than
// convex_polygon_defect's 1e-10 so that what is kept passes it. Dropping it moves the edge by
// at most ~1e-9 of its length: far below the 1e-9 area tolerance of a tiling (though the
// neighbour then no longer shares that edge bit for bit; random sites make this ~1e-9 rare).
constexpr double kCollinearSin = 1e-9;
// Redraws of the sites before giving up (a failed draw has never been observed).
constexpr int kMaxDraws = 16;

std::string point_text(Vec2 p) { return "(" + format_number(p.x) + ", " + format_number(p.y) + ")"; }

void validate_box(const Aabb& box) {
  if (!(is_finite(box.lo) && is_finite(box.hi) && box.width() > 0.0 && box.height() > 0.0)) {
    throw std::invalid_argument("Voronoi rectangle from " + point_text(box.lo) + " to " + point_text(box.hi) +
                                " is not allowed; it needs finite corners and a positive width and height");
  }
}

// A cell under construction: vertex i, and the line that the edge from vertex i to vertex
// i + 1 lies on. Lines are named so that a vertex can be computed from the lines that meet
// there rather than from the clipping history: the same Voronoi vertex then has the same
// coordinates, bit for bit, in each of the three cells that share it, and neighbouring cells
// share edges exactly instead of overlapping by rounding.
struct CellVertex {
  Vec2 position;
  int next_edge_line;  // >= 0: bisector with that site; < 0: a side of the box
};

// The sides of the box, counter-clockwise from the bottom.
constexpr int kBottom = -1, kRight = -2, kTop = -3, kLeft = -4;

bool is_vertical_side(int line) { return line == kRight || line == kLeft; }

double side_coordinate(const Aabb& box, int side) {
  switch (side) {
    case kBottom: return box.lo.y;
    case kRight: return box.hi.x;
    case kTop: return box.hi.y;
    default: return box.lo.x;
  }
}

// The point of the bisector of sites a and b on a side of the box. m and +-n are exact under
// exchanging a and b, so the result does not depend on which cell asks.
Vec2 bisector_on_side(const Aabb& box, Vec2 a, Vec2 b, int side) {
  const Vec2 m = 0.5 * (a + b);
  const Vec2 n = b - a;
  const double c = side_coordinate(box, side);
  if (is_vertical_side(side)) return {c, m.y - (c - m.x) * n.x / n.y};
  return {m.x - (c - m.y) * n.y / n.x, c};
}

// The circumcentre of three sites, evaluated for the sites in index order so that all three
// cells meeting there compute the same double.
Vec2 circumcentre(std::span<const Vec2> sites, int i, int j, int k) {
  if (i > j) std::swap(i, j);
  if (j > k) std::swap(j, k);
  if (i > j) std::swap(i, j);
  const Vec2 a = sites[i];
  const Vec2 b = sites[j] - a;
  const Vec2 c = sites[k] - a;
  const double d = 2.0 * cross(b, c);
  return a + Vec2{(c.y * norm2(b) - b.y * norm2(c)) / d, (b.x * norm2(c) - c.x * norm2(b)) / d};
}

// Where line `edge` (of the cell of `self`) meets the bisector of `self` and `other`.
// `fallback` is the interpolated crossing, used should the closed form be undefined (the
// lines are parallel to rounding, which only a degenerate site set can produce).
Vec2 crossing(const Aabb& box, std::span<const Vec2> sites, int self, int edge, int other, Vec2 fallback) {
  const Vec2 v = edge >= 0 ? circumcentre(sites, self, edge, other)
                           : bisector_on_side(box, sites[self], sites[other], edge);
  return is_finite(v) ? v : fallback;
}

// The cell clipped to the half-plane of points nearer to `self` than to `other`
// (Sutherland-Hodgman against one line, carrying the edge lines along). A vertex exactly on
// the bisector is kept once.
std::vector<CellVertex> clip_by_bisector(const Aabb& box, std::span<const Vec2> sites, int self, int other,
                                         const std::vector<CellVertex>& cell) {
  const Vec2 m = 0.5 * (sites[self] + sites[other]);
  const Vec2 n = sites[other] - sites[self];
  std::vector<CellVertex> out;
  out.reserve(cell.size() + 1);
  const size_t count = cell.size();
  for (size_t i = 0; i < count; ++i) {
    const CellVertex& a = cell[i];
    const Vec2 b = cell[(i + 1) % count].position;
    const double sa = dot(a.position - m, n);
    const double sb = dot(b - m, n);
    if (sa <= 0.0) {
      // Leaving the half-plane at a itself: the next edge runs along the bisector.
      out.push_back({a.position, sa == 0.0 && sb > 0.0 ? other : a.next_edge_line});
    }
    if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
      const Vec2 interpolated = a.position + (sa / (sa - sb)) * (b - a.position);
      const Vec2 x = crossing(box, sites, self, a.next_edge_line, other, interpolated);
      // Leaving: the edge after the crossing is the bisector; entering: it is a's line.
      out.push_back({x, sa < 0.0 ? other : a.next_edge_line});
    }
  }
  return out;
}

// Near-coincident and collinear vertices removed, repeatedly, until none is left.
std::vector<Vec2> cleaned(std::vector<Vec2> v) {
  if (v.size() < 3) return v;
  const Aabb box = bounding_box(v);
  const double merge = kMergeRelative * std::max(box.width(), box.height());
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    const size_t n = v.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 prev = v[(i + n - 1) % n];
      const Vec2 e0 = v[i] - prev;
      const Vec2 e1 = v[(i + 1) % n] - v[i];
      const bool coincident = norm(e0) <= merge;
      const bool collinear = !coincident && norm(e1) > merge &&
                             std::abs(cross(e0, e1)) <= kCollinearSin * norm(e0) * norm(e1);
      if (coincident || collinear) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return v;
}

std::vector<Vec2> voronoi_cell(const Aabb& box, std::span<const Vec2> sites, int self) {
  const Vec2 p = sites[self];
  // Other sites nearest first; ties broken by index so the order (and hence every rounding)
  // is the same with any sort implementation.
  std::vector<std::pair<double, int>> order;
  order.reserve(sites.size());
  for (int j = 0; j < static_cast<int>(sites.size()); ++j) {
    if (j != self) order.push_back({norm2(sites[j] - p), j});
  }
  std::sort(order.begin(), order.end());

  std::vector<CellVertex> cell{{box.lo, kBottom}, {{box.hi.x, box.lo.y}, kRight}, {box.hi, kTop},
                               {{box.lo.x, box.hi.y}, kLeft}};
  auto farthest2 = [&] {
    double r2 = 0.0;
    for (const CellVertex& v : cell) r2 = std::max(r2, norm2(v.position - p));
    return r2;
  };
  double r2 = farthest2();
  for (const auto& [d2, j] : order) {
    // The bisector of a site at distance d is d/2 from p: past every vertex once d > 2 r.
    if (d2 > 4.0 * r2) break;
    cell = clip_by_bisector(box, sites, self, j, cell);
    r2 = farthest2();
  }
  std::vector<Vec2> vertices;
  vertices.reserve(cell.size());
  for (const CellVertex& v : cell) vertices.push_back(v.position);
  return cleaned(std::move(vertices));
}

std::vector<Vec2> uniform_sites(const Aabb& box, int count, std::mt19937_64& rng) {
  std::vector<Vec2> sites;
  sites.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double x = uniform_between(rng, box.lo.x, box.hi.x);
    const double y = uniform_between(rng, box.lo.y, box.hi.y);
    sites.push_back({x, y});
  }
  return sites;
}

// The cells as ConvexPolygons, or an empty vector if any cell is not a valid one.
std::vector<ConvexPolygon> as_convex_polygons(const std::vector<std::vector<Vec2>>& cells) {
  std::vector<ConvexPolygon> out;
  out.reserve(cells.size());
  for (const std::vector<Vec2>& c : cells) {
    if (!convex_polygon_defect(c).empty()) return {};
    out.push_back(ConvexPolygon::trusted(c));
  }
  return out;
}

}  // namespace

std::vector<std::vector<Vec2>> voronoi_cell_vertices(const Aabb& box, std::span<const Vec2> sites) {
  validate_box(box);
  for (size_t i = 0; i < sites.size(); ++i) {
    const Vec2 s = sites[i];
    if (!(is_finite(s) && s.x >= box.lo.x && s.x <= box.hi.x && s.y >= box.lo.y && s.y <= box.hi.y)) {
      throw std::invalid_argument("Voronoi site " + std::to_string(i) + " = " + point_text(s) +
                                  " is not inside the rectangle from " + point_text(box.lo) + " to " +
                                  point_text(box.hi));
    }
  }
  // Equal sites have no bisector. Sorting a copy finds them in O(N log N).
  std::vector<std::pair<double, double>> sorted;
  sorted.reserve(sites.size());
  for (Vec2 s : sites) sorted.push_back({s.x, s.y});
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw std::invalid_argument("two Voronoi sites coincide; every site must be distinct");
  }

  std::vector<std::vector<Vec2>> cells;
  cells.reserve(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) cells.push_back(voronoi_cell(box, sites, static_cast<int>(i)));
  return cells;
}

VoronoiTessellation random_voronoi(const Aabb& box, int count, std::uint64_t seed, int lloyd_iterations) {
  validate_box(box);
  if (count < 1) {
    throw std::invalid_argument("Voronoi cell count = " + std::to_string(count) + " must be 1 or more");
  }
  if (lloyd_iterations < 0) {
    throw std::invalid_argument("lloyd_iterations = " + std::to_string(lloyd_iterations) +
                                " must be 0 or more");
  }
  std::mt19937_64 rng(seed);
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    std::vector<Vec2> sites = uniform_sites(box, count, rng);
    std::vector<std::vector<Vec2>> cells = voronoi_cell_vertices(box, sites);
    for (int k = 0; k < lloyd_iterations; ++k) {
      // A cell's centroid lies inside it, hence inside the box, and distinct cells have
      // distinct centroids: the relaxed sites are valid sites again.
      for (size_t i = 0; i < cells.size(); ++i) sites[i] = centroid(cells[i]);
      cells = voronoi_cell_vertices(box, sites);
    }
    std::vector<ConvexPolygon> polygons = as_convex_polygons(cells);
    if (!polygons.empty()) return {box, std::move(sites), std::move(polygons)};
  }
  throw std::runtime_error("random_voronoi: no valid tessellation of " + std::to_string(count) +
                           " cells in " + std::to_string(kMaxDraws) + " draws (seed " + std::to_string(seed) + ")");
}

}  // namespace kerf
