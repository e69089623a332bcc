// Thousands of random removal events on a row of 20 rectangles (docs/model.md section 4): the
// surface stays a valid set of convex polygons that do not overlap, and its area goes down by
// exactly what each event reports as removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "physics/fracture/surface_cut.h"
#include "surface_fixtures.h"

namespace kerf {
namespace {

constexpr double um = 1e-6;
constexpr double kWindow = 500 * um;

// Where a vertical line at x meets the top of the surface: the highest point of any polygon
// on it, and the outward normal of the edge there. Empty if the line misses the surface.
struct Hit {
  Vec2 point;
  Vec2 normal;
};
std::optional<Hit> top_of_surface(const std::vector<ConvexPolygon>& surface, double x) {
  std::optional<Hit> best;
  for (const ConvexPolygon& p : surface) {
    const int n = p.size();
    for (int i = 0; i < n; ++i) {
      const Vec2 a = p[i], b = p[(i + 1) % n];
      // Upper edges of a CCW polygon run right to left (b.x < a.x).
      if (!(b.x < a.x) || x < b.x || x > a.x) continue;
      const double t = (a.x - x) / (a.x - b.x);
      const Vec2 q{x, a.y + t * (b.y - a.y)};
      if (!best || q.y > best->point.y) {
        const Vec2 e = b - a;
        best = Hit{q, (1.0 / norm(e)) * Vec2{-e.y, e.x}};  // left of the edge: outward
      }
    }
  }
  return best;
}

struct RandomEventStats {
  int events = 0;
  int cutting_events = 0;
  double removed = 0.0;
  double dropped = 0.0;
  int dropped_pieces = 0;
  double worst_relative_books = 0.0;
  double worst_overlap = 0.0;
  int max_vertices = 0;
  double smallest_area = INFINITY;
  double thinnest = INFINITY;  // 2 A / perimeter, m
  size_t polygons = 0;
};

RandomEventStats run_random_events(uint64_t seed, int events) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ConvexPolygon> surface = testing::rectangle_row(20, 25 * um, 100 * um);
  const double initial = testing::total_area(surface);
  RandomEventStats stats;
  double previous_total = initial;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int e = 0; e < events; ++e) {
    const double x = kWindow * unit(rng);
    const std::optional<Hit> hit = top_of_surface(surface, x);
    if (!hit) continue;
    // The contact point a little inside the surface, the normal tilted up to +-25 degrees off
    // the local edge normal, a force between F_crit and 5 F_crit.
    const double tilt = (unit(rng) - 0.5) * 50.0 * std::numbers::pi / 180.0;
    const Vec2 n = hit->normal;
    const Vec2 normal{std::cos(tilt) * n.x - std::sin(tilt) * n.y, std::sin(tilt) * n.x + std::cos(tilt) * n.y};
    const Vec2 point = hit->point - 0.05 * um * n;
    const double force = 0.03 + 0.12 * unit(rng);
    const Fragment fragment = indentation_fragment(point, normal, force);

    const SurfaceCut cut = cut_surface(surface, fragment);
    testing::expect_consistent_cut(surface, cut);
    const double total = testing::total_area(cut.surface);
    const double lost = testing::area_lost(surface, cut);
    if (cut.removed_area > 0.0) {
      stats.worst_relative_books = std::max(stats.worst_relative_books, std::abs(lost - cut.removed_area) / cut.removed_area);
      ++stats.cutting_events;
    } else {
      EXPECT_EQ(lost, 0.0);
    }
    EXPECT_GE(lost, 0.0) << "event " << e;  // never grows
    // The plain sums agree too, to their own rounding (at most eps of the total per term).
    EXPECT_NEAR(previous_total - total, cut.removed_area, 1e-9 * cut.removed_area + surface.size() * eps * initial);
    previous_total = total;
    stats.removed += cut.removed_area;
    stats.dropped += cut.dropped_area;
    stats.dropped_pieces += cut.dropped_pieces;
    surface = cut.surface;
    ++stats.events;
    if (e % 250 == 249) stats.worst_overlap = std::max(stats.worst_overlap, testing::largest_shared_area(surface));
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "seed " << seed << " event " << e;
      return stats;
    }
  }
  stats.worst_overlap = std::max(stats.worst_overlap, testing::largest_shared_area(surface));
  for (const ConvexPolygon& p : surface) {
    EXPECT_EQ(convex_polygon_defect(p.vertices()), "");
    stats.max_vertices = std::max(stats.max_vertices, p.size());
    const double area = signed_area(p.vertices());
    double perimeter = 0.0;
    for (int i = 0; i < p.size(); ++i) perimeter += norm(p[(i + 1) % p.size()] - p[i]);
    stats.smallest_area = std::min(stats.smallest_area, area);
    stats.thinnest = std::min(stats.thinnest, 2 * area / perimeter);
  }
  stats.polygons = surface.size();
  const double final_total = testing::total_area(surface);
  // The books over the whole run: initial minus everything removed.
  EXPECT_NEAR(final_total, initial - stats.removed, 1e-9 * stats.removed);
  return stats;
}

TEST(SurfaceCutRandom, ThousandsOfEventsKeepAValidSurfaceAndBalancedBooks) {
  for (uint64_t seed : {1u, 2u}) {
    const RandomEventStats s = run_random_events(seed, 3000);
    EXPECT_GT(s.cutting_events, 2900);
    EXPECT_LE(s.max_vertices, kMaxPolygonVertices);
    // No two polygons share area beyond what rounding of 500 um coordinates allows: a few ulp
    // of 500 um (1e-19 m) times an edge (up to 100 um).
    const double rounding = 8 * std::numeric_limits<double>::epsilon() * kWindow * 100 * um;
    EXPECT_LE(s.worst_overlap, rounding);
    std::printf("seed %llu: %d events (%d cutting), removed %.6g um^2 (%.3g um^2 in %d dropped slivers), "
                "worst |lost - removed| / removed %.3g, worst shared area %.3g m^2, %zu polygons, "
                "most vertices %d, smallest area %.3g um^2, thinnest (2A/perimeter) %.3g um\n",
                static_cast<unsigned long long>(seed), s.events, s.cutting_events, s.removed * 1e12, s.dropped * 1e12,
                s.dropped_pieces, s.worst_relative_books, s.worst_overlap, s.polygons, s.max_vertices,
                s.smallest_area * 1e12, s.thinnest * 1e6);
  }
}

}  // namespace
}  // namespace kerf
