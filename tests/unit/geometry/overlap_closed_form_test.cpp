// Overlap area, centroid and normal against closed forms, to 1e-12 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "polygon_fixtures.h"

namespace kerf {
namespace {

using testing::overlap_of;
using testing::poly;
using testing::square;

constexpr double kTol = 1e-12;

// Applies one rigid motion to a whole configuration.
ConvexPolygon moved(const ConvexPolygon& p, const RigidTransform& xf) { return p.transformed(xf); }

TEST(OverlapClosedForm, OffsetUnitSquares) {
  for (const Vec2 offset : {Vec2{0.3, 0.2}, Vec2{-0.75, 0.1}, Vec2{0.05, -0.9}}) {
    const Overlap o = overlap_of(square({0, 0}, 1), square(offset, 1));
    const double w = 1 - std::abs(offset.x), h = 1 - std::abs(offset.y);
    ASSERT_TRUE(o.overlapping());
    EXPECT_NEAR(o.area, w * h, kTol * w * h);
    // The overlap is the rectangle between the two squares' inner edges.
    EXPECT_NEAR(o.centroid.x, offset.x / 2, kTol);
    EXPECT_NEAR(o.centroid.y, offset.y / 2, kTol);
    EXPECT_EQ(o.normal_source, NormalSource::kCrossingChord);
  }
}

TEST(OverlapClosedForm, OffsetUnitSquaresRotatedTogether) {
  const Vec2 offset{0.3, 0.2};
  for (double angle : {0.1, 0.7853981633974483, 2.0, -1.3}) {
    const RigidTransform xf = RigidTransform::from(angle, {12.5, -3.0});
    const Overlap o = overlap_of(moved(square({0, 0}, 1), xf), moved(square(offset, 1), xf));
    ASSERT_TRUE(o.overlapping());
    EXPECT_NEAR(o.area, 0.7 * 0.8, kTol * 0.56);
    const Vec2 c = xf.apply(0.5 * offset);
    EXPECT_NEAR(o.centroid.x, c.x, kTol * 12.5);
    EXPECT_NEAR(o.centroid.y, c.y, kTol * 12.5);
  }
}

TEST(OverlapClosedForm, SquareAndItsRotationMakeARegularOctagon) {
  // A unit square and the same square turned by 45 degrees about its centre overlap in a
  // regular octagon of apothem 1/2: area 8 (1/2)^2 tan(pi/8) = 2 (sqrt 2 - 1).
  const ConvexPolygon a = square({0, 0}, 1);
  const ConvexPolygon b = a.transformed(RigidTransform::from(std::numbers::pi / 4, {0, 0}));
  const Overlap o = overlap_of(a, b);
  const double area = 2.0 * (std::sqrt(2.0) - 1.0);
  EXPECT_NEAR(o.area, area, kTol * area);
  EXPECT_NEAR(o.centroid.x, 0.0, kTol);
  EXPECT_NEAR(o.centroid.y, 0.0, kTol);
  EXPECT_EQ(o.polygon.size(), 8);
  // Eight crossings: the chord rule does not apply, the fallback gives a unit normal.
  EXPECT_EQ(o.crossing_count, 8);
  EXPECT_EQ(o.normal_source, NormalSource::kMinimumPenetration);
  EXPECT_NEAR(norm(o.normal), 1.0, kTol);
}

TEST(OverlapClosedForm, TriangleCuttingASquareCorner) {
  // The triangle's long edge is the line x + y = 1.8; it cuts the corner triangle
  // (0.8, 1), (1, 0.8), (1, 1) off the unit square.
  const ConvexPolygon sq = square({0.5, 0.5}, 1);
  const ConvexPolygon tri = poly({{1.2, 0.6}, {1.2, 1.2}, {0.6, 1.2}});
  const Overlap o = overlap_of(sq, tri);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, 0.02, kTol * 0.02);
  EXPECT_NEAR(o.centroid.x, 2.8 / 3.0, kTol);
  EXPECT_NEAR(o.centroid.y, 2.8 / 3.0, kTol);
  // The boundaries cross at (0.8, 1) and (1, 0.8): the contact line is x + y = 1.8 and the
  // normal points from the square to the triangle, along (1, 1).
  EXPECT_EQ(o.crossing_count, 2);
  EXPECT_EQ(o.normal_source, NormalSource::kCrossingChord);
  EXPECT_NEAR(o.normal.x, std::sqrt(0.5), kTol);
  EXPECT_NEAR(o.normal.y, std::sqrt(0.5), kTol);
  EXPECT_NEAR(o.tangent.x, -std::sqrt(0.5), kTol);
  EXPECT_NEAR(o.tangent.y, std::sqrt(0.5), kTol);
  EXPECT_NEAR(std::abs(cross(o.p2 - o.p1, o.normal)), std::sqrt(0.08), kTol);
}

TEST(OverlapClosedForm, SmallPolygonWhollyInsideALargeOne) {
  // A 1 um hexagon inside a 500 um block: the overlap is the hexagon itself.
  const ConvexPolygon block = square({0, 0}, 500e-6);
  const ConvexPolygon hex = regular_polygon(6, 0.5e-6, {30e-6, -20e-6}, 0.2);
  for (const bool swap : {false, true}) {
    const Overlap o = swap ? overlap_of(hex, block) : overlap_of(block, hex);
    const PolygonProperties p = polygon_properties(hex.vertices());
    ASSERT_TRUE(o.overlapping());
    EXPECT_NEAR(o.area, p.area, kTol * p.area);
    EXPECT_NEAR(o.centroid.x, p.centroid.x, kTol * 500e-6);
    EXPECT_NEAR(o.centroid.y, p.centroid.y, kTol * 500e-6);
    // No boundary crossing: the documented fallback normal, finite and of unit length.
    EXPECT_EQ(o.crossing_count, 0);
    EXPECT_EQ(o.normal_source, NormalSource::kMinimumPenetration);
    EXPECT_NEAR(norm(o.normal), 1.0, kTol);
  }
}

TEST(OverlapClosedForm, MinimumPenetrationFallbackPointsOutOfTheNearestFace) {
  // A small square deep inside a big one, nearest the big one's right face: the least motion
  // that separates them is along +x, so the normal from big to small is +x.
  const Overlap o = overlap_of(square({0, 0}, 10), square({4.0, 1.0}, 1));
  EXPECT_EQ(o.normal_source, NormalSource::kMinimumPenetration);
  EXPECT_NEAR(o.normal.x, 1.0, kTol);
  EXPECT_NEAR(o.normal.y, 0.0, kTol);
}

TEST(OverlapClosedForm, FlatFaceOverlapIsEdgeTimesPenetration) {
  // A 12.8 um square pressed 40 pm into a wide block: area = edge x depth. This is the
  // physical regime (docs/model.md section 9), computed in the grain's local frame.
  const double side = 12.8e-6, depth = 4e-11;
  const ConvexPolygon grain = square({0, 0}, side);
  const ConvexPolygon block = rectangle({-250e-6, -side / 2 - 20e-6},
                                                 {250e-6, -side / 2 + depth});
  const Overlap o = overlap_of(grain, block);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, side * depth, 1e-9 * side * depth);
  EXPECT_NEAR(o.normal.y, -1.0, 1e-12);
  EXPECT_NEAR(o.centroid.y, -side / 2 + depth / 2, 1e-9 * depth);
}

}  // namespace
}  // namespace kerf
