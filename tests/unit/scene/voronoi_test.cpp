// Voronoi tessellations of a rectangle: valid cells that tile it without overlap, and Lloyd
// relaxation making them more equal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "geometry/overlap.h"
#include "scene/voronoi.h"

namespace kerf {
namespace {

// A window of the size a scene uses (500 um x 100 um), in metres.
constexpr Aabb kWindow{{1e-4, -2e-5}, {6e-4, 8e-5}};
constexpr double kWindowArea = 5e-4 * 1e-4;

double coefficient_of_variation(const std::vector<ConvexPolygon>& cells) {
  double sum = 0.0, sum2 = 0.0;
  for (const ConvexPolygon& c : cells) {
    const double a = signed_area(c.vertices());
    sum += a;
    sum2 += a * a;
  }
  const double n = static_cast<double>(cells.size());
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean;
}

bool contains(const ConvexPolygon& p, Vec2 q) {
  for (int i = 0; i < p.size(); ++i) {
    if (cross(p[(i + 1) % p.size()] - p[i], q - p[i]) < 0.0) return false;
  }
  return true;
}

TEST(Voronoi, TwoSitesSplitTheSquareInHalves) {
  const Aabb box{{0.0, 0.0}, {1.0, 1.0}};
  const std::vector<Vec2> sites{{0.25, 0.5}, {0.75, 0.5}};
  const auto cells = voronoi_cell_vertices(box, sites);
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& c : cells) {
    EXPECT_EQ(c.size(), 4u);
    EXPECT_NEAR(signed_area(c), 0.5, 1e-15);
  }
  EXPECT_NEAR(centroid(cells[0]).x, 0.25, 1e-15);
}

TEST(Voronoi, GridSitesGiveEqualSquaresWithoutDuplicateVertices) {
  // Four sites meet at every interior Voronoi vertex: the clipping makes near-coincident
  // vertices there, which must be merged.
  const Aabb box{{0.0, 0.0}, {1.0, 1.0}};
  std::vector<Vec2> sites;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) sites.push_back({(i + 0.5) / 3.0, (j + 0.5) / 3.0});
  }
  for (const auto& c : voronoi_cell_vertices(box, sites)) {
    EXPECT_EQ(c.size(), 4u);
    EXPECT_EQ(convex_polygon_defect(c), "");
    EXPECT_NEAR(signed_area(c), 1.0 / 9.0, 1e-14);
  }
}

TEST(Voronoi, RandomCellsAreValidAndTileTheRectangle) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (int lloyd : {0, 2}) {
      const VoronoiTessellation t = random_voronoi(kWindow, 300, seed, lloyd);
      ASSERT_EQ(t.cells.size(), 300u);
      double area = 0.0;
      for (size_t i = 0; i < t.cells.size(); ++i) {
        const ConvexPolygon& c = t.cells[i];
        EXPECT_EQ(convex_polygon_defect(c.vertices()), "") << "cell " << i;
        EXPECT_GE(c.size(), kMinPolygonVertices);
        EXPECT_LE(c.size(), kMaxPolygonVertices);
        EXPECT_TRUE(contains(c, t.sites[i])) << "cell " << i << " does not hold its site";
        area += signed_area(c.vertices());
      }
      EXPECT_NEAR(area, kWindowArea, 1e-9 * kWindowArea) << "seed " << seed << ", lloyd " << lloyd;
    }
  }
}

TEST(Voronoi, NeighbouringCellsDoNotOverlap) {
  // Cells share their vertices bit for bit (voronoi.h), so a shared edge is a touch of zero
  // area, never an overlap, not even a sliver of rounding.
  for (int lloyd : {0, 2}) {
    const VoronoiTessellation t = random_voronoi(kWindow, 300, 11, lloyd);
    int pairs = 0, touching = 0;
    for (size_t i = 0; i < t.cells.size(); ++i) {
      for (size_t j = i + 1; j < t.cells.size(); ++j) {
        const Aabb bi = bounding_box(t.cells[i].vertices());
        const Aabb bj = bounding_box(t.cells[j].vertices());
        if (!overlaps(bi, bj)) continue;  // not neighbours
        ++pairs;
        // In the pair frame of cell i, as overlap.h asks.
        const Vec2 origin = centroid(t.cells[i].vertices());
        const Overlap o = compute_overlap(PlacedPolygon::from(t.cells[i].translated(-origin)),
                                          PlacedPolygon::from(t.cells[j].translated(-origin)));
        if (o.kind == OverlapKind::kTouching) ++touching;
        EXPECT_NE(o.kind, OverlapKind::kOverlapping) << "cells " << i << " and " << j << ", area " << o.area;
        EXPECT_EQ(o.area, 0.0);
      }
    }
    std::printf("[ measured ] lloyd %d: %d pairs with overlapping boxes, %d touching, none overlapping\n", lloyd,
                pairs, touching);
    // A planar tiling of N cells has about 3 N shared edges.
    EXPECT_GT(touching, 2 * 300);
  }
}

TEST(Voronoi, ManySeedsGiveValidTilings) {
  const Aabb box{{0.0, 0.0}, {1.0, 1.0}};
  for (std::uint64_t seed = 100; seed < 300; ++seed) {
    const VoronoiTessellation t = random_voronoi(box, 60, seed);
    double area = 0.0;
    for (const ConvexPolygon& c : t.cells) {
      ASSERT_EQ(convex_polygon_defect(c.vertices()), "") << "seed " << seed;
      area += signed_area(c.vertices());
    }
    ASSERT_NEAR(area, 1.0, 1e-12) << "seed " << seed;
  }
}

TEST(Voronoi, LloydRelaxationMakesCellAreasMoreEqual) {
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    const double cv0 = coefficient_of_variation(random_voronoi(kWindow, 400, seed, 0).cells);
    const double cv1 = coefficient_of_variation(random_voronoi(kWindow, 400, seed, 1).cells);
    const double cv2 = coefficient_of_variation(random_voronoi(kWindow, 400, seed, 2).cells);
    std::printf("[ measured ] seed %d: area CV %.3f (no Lloyd), %.3f (1), %.3f (2)\n",
                static_cast<int>(seed), cv0, cv1, cv2);
    EXPECT_LT(cv1, cv0);
    EXPECT_LT(cv2, cv1);
  }
}

TEST(Voronoi, SameSeedSameCells) {
  const VoronoiTessellation a = random_voronoi(kWindow, 50, 99);
  const VoronoiTessellation b = random_voronoi(kWindow, 50, 99);
  const VoronoiTessellation c = random_voronoi(kWindow, 50, 100);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  bool differs = false;
  for (size_t i = 0; i < a.cells.size(); ++i) {
    ASSERT_EQ(a.cells[i].size(), b.cells[i].size());
    for (int k = 0; k < a.cells[i].size(); ++k) EXPECT_EQ(a.cells[i][k], b.cells[i][k]);
    differs = differs || !(a.sites[i] == c.sites[i]);
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace kerf
