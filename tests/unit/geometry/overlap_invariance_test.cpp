// Symmetry and invariance of the overlap: swapping the pair, and moving both polygons rigidly.
#include <gtest/gtest.h>

#include <random>

#include "polygon_fixtures.h"

namespace kerf {
namespace {

using testing::overlap_of;

TEST(OverlapInvariance, SwappingThePairKeepsAreaAndFlipsTheNormal) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon b = testing::random_convex_polygon(rng, {u(rng), u(rng)}, 1.0);
    const Overlap ab = overlap_of(a, b);
    const Overlap ba = overlap_of(b, a);
    ASSERT_EQ(ab.kind, ba.kind);
    if (!ab.overlapping()) continue;
    ++compared;
    EXPECT_NEAR(ab.area, ba.area, 1e-12 * ab.area);
    EXPECT_NEAR(ab.centroid.x, ba.centroid.x, 1e-12);
    EXPECT_NEAR(ab.centroid.y, ba.centroid.y, 1e-12);
    EXPECT_EQ(ab.normal_source, ba.normal_source);
    if (ab.normal_source == NormalSource::kCrossingChord) {
      EXPECT_NEAR(ab.normal.x, -ba.normal.x, 1e-12);
      EXPECT_NEAR(ab.normal.y, -ba.normal.y, 1e-12);
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(OverlapInvariance, RigidMotionOfBothLeavesAreaUnchanged) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon b = testing::random_convex_polygon(rng, {0.8 * u(rng), 0.8 * u(rng)}, 1.0);
    const RigidTransform xf = RigidTransform::from(3.0 * u(rng), {5 * u(rng), 5 * u(rng)});
    const Overlap before = overlap_of(a, b);
    const Overlap after = overlap_of(a.transformed(xf), b.transformed(xf));
    ASSERT_EQ(before.kind, after.kind) << trial;
    if (!before.overlapping()) continue;
    EXPECT_NEAR(after.area, before.area, 1e-12 * before.area) << trial;
    const Vec2 c = xf.apply(before.centroid);
    EXPECT_NEAR(after.centroid.x, c.x, 1e-12 * 10);
    EXPECT_NEAR(after.centroid.y, c.y, 1e-12 * 10);
    if (before.normal_source == NormalSource::kCrossingChord) {
      const Vec2 n = xf.rotation.apply(before.normal);
      EXPECT_NEAR(after.normal.x, n.x, 1e-9);
      EXPECT_NEAR(after.normal.y, n.y, 1e-9);
    }
  }
}

}  // namespace
}  // namespace kerf
