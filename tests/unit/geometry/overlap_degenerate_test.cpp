// The degenerate configurations a real run produces: each gives a sound answer, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "polygon_fixtures.h"

namespace kerf {
namespace {

using testing::overlap_of;
using testing::poly;
using testing::square;

void expect_finite(const Overlap& o) {
  EXPECT_TRUE(std::isfinite(o.area));
  EXPECT_TRUE(is_finite(o.centroid));
  EXPECT_TRUE(is_finite(o.normal));
  EXPECT_TRUE(is_finite(o.tangent));
  if (o.overlapping()) {
    EXPECT_NEAR(norm(o.normal), 1.0, 1e-12);
  }
}

TEST(OverlapDegenerate, SharedEdgeFromOutsideIsATouchWithoutArea) {
  const Overlap o = overlap_of(square({0, 0}, 1), square({1, 0}, 1));
  expect_finite(o);
  EXPECT_EQ(o.kind, OverlapKind::kTouching);
  EXPECT_EQ(o.area, 0.0);
}

TEST(OverlapDegenerate, PartlySharedEdgeFromOutside) {
  const Overlap o = overlap_of(square({0, 0}, 1), square({1, 0.4}, 1));
  expect_finite(o);
  EXPECT_EQ(o.kind, OverlapKind::kTouching);
  EXPECT_EQ(o.area, 0.0);
}

TEST(OverlapDegenerate, CollinearEdgesOnTheSameSide) {
  // Side by side overlapping squares whose top and bottom edges lie on the same lines:
  // the overlap is the rectangle [0.5, 1] x [0, 1].
  const Overlap o = overlap_of(rectangle({0, 0}, {1, 1}), rectangle({0.5, 0}, {1.5, 1}));
  expect_finite(o);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, 0.5, 1e-12);
  EXPECT_NEAR(o.centroid.x, 0.75, 1e-12);
  EXPECT_NEAR(o.centroid.y, 0.5, 1e-12);
}

TEST(OverlapDegenerate, IdenticalPolygons) {
  const ConvexPolygon h = regular_polygon(6, 1.0, {0.2, 0.1}, 0.3);
  const Overlap o = overlap_of(h, h);
  expect_finite(o);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, polygon_properties(h.vertices()).area, 1e-12);
}

TEST(OverlapDegenerate, VertexExactlyOnAnEdgeTouches) {
  const Overlap o = overlap_of(square({0, 0}, 2), poly({{0, 1}, {1, 2}, {-1, 2}}));
  expect_finite(o);
  EXPECT_EQ(o.kind, OverlapKind::kTouching);
  EXPECT_EQ(o.area, 0.0);
}

TEST(OverlapDegenerate, VertexJustThroughAnEdge) {
  // The tip of a right-angled wedge 1e-9 below the square's top edge: area = depth^2.
  const double d = 1e-9;
  const Overlap o = overlap_of(square({0, 0}, 2), poly({{0, 1 - d}, {1, 2 - d}, {-1, 2 - d}}));
  expect_finite(o);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, d * d, 1e-6 * d * d);
  EXPECT_EQ(o.normal_source, NormalSource::kCrossingChord);
  EXPECT_NEAR(o.normal.y, 1.0, 1e-12);
}

TEST(OverlapDegenerate, VertexOfEachOnTheOthersEdge) {
  // A diamond whose left and bottom vertices sit exactly on the square's top and right edges.
  const Overlap o = overlap_of(square({0, 0}, 2), poly({{1, 0.5}, {2, 1.5}, {1.5, 2}, {0.5, 1}}));
  expect_finite(o);
  // The overlap is the triangle (0.5, 1), (1, 0.5), (1, 1): area 1/8.
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, 0.125, 1e-12);
}

TEST(OverlapDegenerate, NearlyParallelEdges) {
  // A block tilted by 1e-10 rad resting 1e-6 into another: area = width x depth to rounding.
  for (double tilt : {1e-10, -1e-10, 1e-14}) {
    const ConvexPolygon top = rectangle({-1, 0}, {1, 1}).transformed(RigidTransform::from(tilt, {0, -1e-6}));
    const Overlap o = overlap_of(rectangle({-2, -1}, {2, 0}), top);
    expect_finite(o);
    ASSERT_TRUE(o.overlapping());
    EXPECT_NEAR(o.area, 2e-6, 1e-9 * 2e-6) << tilt;
    EXPECT_NEAR(o.normal.y, 1.0, 1e-9) << tilt;
  }
}

TEST(OverlapDegenerate, VeryDifferentSizes) {
  // A 1 um square half into the edge of a 500 um block; and the block against it.
  const ConvexPolygon block = square({0, 0}, 500e-6);
  const ConvexPolygon grain = square({250e-6, 17e-6}, 1e-6).transformed(
      RigidTransform::from(0.3, {0, 0}));
  const ConvexPolygon small = square({250e-6 + 0.2e-6, 0.3e-6}, 1e-6);
  const Overlap o = overlap_of(block, small);
  expect_finite(o);
  ASSERT_TRUE(o.overlapping());
  EXPECT_NEAR(o.area, 0.3e-12, 1e-9 * 0.3e-12);
  EXPECT_NEAR(o.normal.x, 1.0, 1e-9);
  expect_finite(overlap_of(grain, block));
}

TEST(OverlapDegenerate, ZeroAreaSliverIsNoContact) {
  // Two triangles meeting along a segment from opposite sides.
  const Overlap o = overlap_of(poly({{0, 0}, {1, 0}, {0, 1}}), poly({{1, 0}, {1, 1}, {0, 1}}));
  expect_finite(o);
  EXPECT_EQ(o.area, 0.0);
  EXPECT_FALSE(o.overlapping());
}

TEST(OverlapDegenerate, ApartPolygonsWithOverlappingBoxes) {
  const Overlap o = overlap_of(poly({{0, 0}, {1, 0}, {0, 1}}), poly({{1, 0.6}, {1, 1}, {0.6, 1}}));
  expect_finite(o);
  EXPECT_EQ(o.kind, OverlapKind::kSeparate);
  EXPECT_EQ(o.stage, OverlapStage::kSeparatingAxis);
}

}  // namespace
}  // namespace kerf
