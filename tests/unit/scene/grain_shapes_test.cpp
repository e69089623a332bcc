// Grain shapes: Voronoi cells recentred and scaled to drawn sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "scene/grain_shapes.h"
#include "scene/grit.h"

namespace kerf {
namespace {

bool identical(const std::vector<ConvexPolygon>& a, const std::vector<ConvexPolygon>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (int k = 0; k < a[i].size(); ++k) {
      if (!(a[i][k] == b[i][k])) return false;
    }
  }
  return true;
}

TEST(GrainSize, IsTheDiameterOfTheCircleOfEqualArea) {
  const std::vector<Vec2> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR(grain_size_of(square), std::sqrt(16.0 / std::numbers::pi), 1e-15);
  // A regular 16-gon of circumradius r is nearly its circumcircle: size just under 2 r.
  std::vector<Vec2> sixteen;
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16.0;
    sixteen.push_back({std::cos(a), std::sin(a)});
  }
  const double expected = std::sqrt(4.0 * 0.5 * 16.0 * std::sin(2.0 * std::numbers::pi / 16.0) / std::numbers::pi);
  EXPECT_NEAR(grain_size_of(sixteen), expected, 1e-15);
  EXPECT_LT(grain_size_of(sixteen), 2.0);
}

TEST(GrainShapes, SizesEqualTheDrawnSizes) {
  const Grains g = grain_shapes(40, fit_lognormal(require_grit("F500").sizes), 1234);
  ASSERT_EQ(g.sizes_m.size(), 40u);
  ASSERT_EQ(g.shapes.size(), 40u);
  double worst = 0.0;
  for (size_t i = 0; i < g.shapes.size(); ++i) {
    const ConvexPolygon& s = g.shapes[i];
    EXPECT_EQ(convex_polygon_defect(s.vertices()), "") << i;
    const double relative = std::abs(grain_size_of(s) - g.sizes_m[i]) / g.sizes_m[i];
    worst = std::max(worst, relative);
    EXPECT_LE(relative, 1e-12) << i;
    // Recentred: the centroid is the body origin.
    const Vec2 c = centroid(s.vertices());
    EXPECT_LE(norm(c), 1e-12 * g.sizes_m[i]) << i;
    // Sizes of a few um, as F500 has.
    EXPECT_GT(g.sizes_m[i], 1e-7);
    EXPECT_LT(g.sizes_m[i], 1e-4);
  }
  std::printf("[ measured ] 40 F500 grains: worst relative size error %.3g\n", worst);
}

TEST(GrainShapes, GivenSizesAreMetExactly) {
  const std::vector<double> sizes{1e-6, 2.5e-6, 12.8e-6, 3e-5, 1.0};
  const std::vector<ConvexPolygon> shapes = grain_shapes(sizes, 5);
  ASSERT_EQ(shapes.size(), sizes.size());
  for (size_t i = 0; i < sizes.size(); ++i) {
    EXPECT_NEAR(grain_size_of(shapes[i]), sizes[i], 1e-12 * sizes[i]) << i;
  }
  EXPECT_TRUE(grain_shapes(std::vector<double>{}, 5).empty());
}

TEST(GrainShapes, SameSeedBitIdenticalDifferentSeedDifferent) {
  const LognormalSize f = fit_lognormal(require_grit("F800").sizes);
  const Grains a = grain_shapes(40, f, 77);
  const Grains b = grain_shapes(40, f, 77);
  const Grains c = grain_shapes(40, f, 78);
  EXPECT_EQ(a.sizes_m, b.sizes_m);
  EXPECT_TRUE(identical(a.shapes, b.shapes));
  EXPECT_NE(a.sizes_m, c.sizes_m);
  EXPECT_FALSE(identical(a.shapes, c.shapes));
  // The shapes alone also depend on the seed, at equal sizes.
  EXPECT_FALSE(identical(grain_shapes(a.sizes_m, 1), grain_shapes(a.sizes_m, 2)));
}

TEST(GrainShapes, ShapesAreInteriorCellsNotRectangleCorners) {
  // A boundary cell would carry a right angle of the rectangle; interior Voronoi cells of a
  // relaxed tessellation are rounder: 5 to 8 vertices are typical.
  const Grains g = grain_shapes(200, fit_lognormal(require_grit("F400").sizes), 3);
  double mean_vertices = 0.0;
  for (const ConvexPolygon& s : g.shapes) mean_vertices += s.size();
  mean_vertices /= static_cast<double>(g.shapes.size());
  std::printf("[ measured ] 200 grains: mean vertex count %.2f\n", mean_vertices);
  EXPECT_GT(mean_vertices, 5.0);
  EXPECT_LT(mean_vertices, 7.0);
}

}  // namespace
}  // namespace kerf
