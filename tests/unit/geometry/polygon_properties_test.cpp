// Area, centroid, polar moment, mean vertex distance and box of convex polygons, against
// closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "kerf/geometry/polygon.h"
#include "polygon_fixtures.h"

namespace kerf {
namespace {


TEST(PolygonProperties, RectangleMatchesClosedForms) {
  const double w = 3.0, h = 2.0;
  const ConvexPolygon r = rectangle({1.0, -1.0}, {1.0 + w, -1.0 + h});
  const PolygonProperties p = polygon_properties(r.vertices());
  EXPECT_NEAR(p.area, w * h, 1e-12 * w * h);
  EXPECT_NEAR(p.centroid.x, 1.0 + w / 2, 1e-12);
  EXPECT_NEAR(p.centroid.y, -1.0 + h / 2, 1e-12);
  // J = A (w^2 + h^2) / 12 for a rectangle about its centroid.
  EXPECT_NEAR(p.polar_moment, w * h * (w * w + h * h) / 12.0, 1e-12 * p.polar_moment);
  EXPECT_NEAR(p.mean_vertex_distance, std::hypot(w / 2, h / 2), 1e-12);
}

TEST(PolygonProperties, RegularPolygonMatchesClosedForms) {
  for (int n = 3; n <= 16; ++n) {
    const double r = 1.7;
    const ConvexPolygon p = regular_polygon(n, r, {0.3, -0.2}, 0.1);
    const PolygonProperties q = polygon_properties(p.vertices());
    const double area = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
    // Polar moment of a regular n-gon of circumradius r: A r^2 (2 + cos(2 pi / n)) / 6.
    const double polar = area * r * r * (2.0 + std::cos(2 * std::numbers::pi / n)) / 6.0;
    EXPECT_NEAR(q.area, area, 1e-12 * area) << n;
    EXPECT_NEAR(q.polar_moment, polar, 1e-12 * polar) << n;
    EXPECT_NEAR(q.centroid.x, 0.3, 1e-12) << n;
    EXPECT_NEAR(q.centroid.y, -0.2, 1e-12) << n;
    EXPECT_NEAR(q.mean_vertex_distance, r, 1e-12) << n;
  }
}

TEST(PolygonProperties, TriangleCentroidIsVertexMean) {
  const ConvexPolygon t = testing::poly({{0, 0}, {4, 0}, {1, 3}});
  const PolygonProperties p = polygon_properties(t.vertices());
  EXPECT_NEAR(p.area, 6.0, 1e-12);
  EXPECT_NEAR(p.centroid.x, 5.0 / 3.0, 1e-12);
  EXPECT_NEAR(p.centroid.y, 1.0, 1e-12);
}

TEST(PolygonProperties, SmallPolygonFarFromOriginKeepsPrecision) {
  // A 1 um square 0.5 m from the origin: a naive shoelace sum would lose ~11 digits.
  const ConvexPolygon s = testing::square({0.5, 0.25}, 1e-6);
  const PolygonProperties p = polygon_properties(s.vertices());
  EXPECT_NEAR(p.area, 1e-12, 1e-9 * 1e-12);
  EXPECT_NEAR(p.polar_moment, 1e-24 / 6.0, 1e-8 * 1e-24);
}

TEST(PolygonProperties, AssignRotatedIsTransformedAndItsBoxToTheBit) {
  // The engine's per-step turn (two lanes at a time) against the plain rotation and box.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  ConvexPolygon turned;
  for (int trial = 0; trial < 2000; ++trial) {
    const ConvexPolygon local = testing::random_convex_polygon(rng, {0.0, 0.0}, 1e-5, 16);
    const Rotation r = Rotation::from_angle(angle(rng));
    const Aabb box = turned.assign_rotated(local, r);
    const ConvexPolygon expected = local.transformed({r, {0.0, 0.0}});
    const Aabb expected_box = bounding_box(expected.vertices());
    ASSERT_EQ(turned.size(), expected.size());
    for (int k = 0; k < turned.size(); ++k) {
      ASSERT_EQ(turned[k].x, expected[k].x) << "trial " << trial << " vertex " << k;
      ASSERT_EQ(turned[k].y, expected[k].y) << "trial " << trial << " vertex " << k;
    }
    ASSERT_EQ(box.lo.x, expected_box.lo.x);
    ASSERT_EQ(box.lo.y, expected_box.lo.y);
    ASSERT_EQ(box.hi.x, expected_box.hi.x);
    ASSERT_EQ(box.hi.y, expected_box.hi.y);
  }
}

TEST(PolygonProperties, BoundingBoxAndRigidTransform) {
  const ConvexPolygon t = testing::poly({{0, 0}, {2, 0}, {0, 1}});
  const Aabb box = bounding_box(t.vertices());
  EXPECT_EQ(box.lo, (Vec2{0, 0}));
  EXPECT_EQ(box.hi, (Vec2{2, 1}));
  const RigidTransform xf = RigidTransform::from(std::numbers::pi / 2, {5, 5});
  const ConvexPolygon u = t.transformed(xf);
  // Rotating by 90 degrees maps (2, 0) to (0, 2); then shift by (5, 5).
  EXPECT_NEAR(u[1].x, 5.0, 1e-12);
  EXPECT_NEAR(u[1].y, 7.0, 1e-12);
  EXPECT_NEAR(signed_area(u.vertices()), signed_area(t.vertices()), 1e-12);
  const Vec2 back = xf.apply_inverse(u[2]);
  EXPECT_NEAR(back.x, 0.0, 1e-12);
  EXPECT_NEAR(back.y, 1.0, 1e-12);
}

}  // namespace
}  // namespace kerf
