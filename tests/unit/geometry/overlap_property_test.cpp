// Thousands of random convex pairs (fixed seed) against an independent slow reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/separating_axis.h"
#include "polygon_fixtures.h"

namespace kerf {
namespace {

struct Tally {
  int overlapping = 0;
  int separate = 0;
};

// Checks one pair; returns what happened so the caller can check the mix of cases.
void check_pair(const ConvexPolygon& a, const ConvexPolygon& b, Tally& tally) {
  const Overlap o = testing::overlap_of(a, b);
  const testing::ReferenceOverlap ref = testing::reference_overlap(a, b);
  const double area_a = polygon_properties(a.vertices()).area;
  const double area_b = polygon_properties(b.vertices()).area;
  const double smaller = std::min(area_a, area_b);
  const double size = std::sqrt(std::max(area_a, area_b));

  ASSERT_TRUE(std::isfinite(o.area));
  ASSERT_TRUE(is_finite(o.centroid) && is_finite(o.normal));
  // Never more than either polygon.
  EXPECT_LE(o.area, smaller * (1 + 1e-12));
  // Zero exactly when the full separating-axis test says the pair is apart.
  const bool apart = separated_on_any_face_axis(a.vertices(), b.vertices());
  EXPECT_EQ(apart, o.area == 0.0) << "apart " << apart << " area " << o.area;
  // The fast reject never throws away a pair that overlaps.
  if (o.stage == OverlapStage::kBoundingBox || o.stage == OverlapStage::kSeparatingAxis) {
    EXPECT_TRUE(apart);
  }
  // Agreement with the reference to 1e-9 of the smaller area (and of the size for points).
  EXPECT_NEAR(o.area, ref.area, 1e-9 * smaller);
  if (o.overlapping() && ref.area > 1e-6 * smaller) {
    EXPECT_NEAR(o.centroid.x, ref.centroid.x, 1e-9 * size);
    EXPECT_NEAR(o.centroid.y, ref.centroid.y, 1e-9 * size);
    EXPECT_NEAR(norm(o.normal), 1.0, 1e-12);
    EXPECT_NEAR(dot(o.normal, o.tangent), 0.0, 1e-12);
  }
  tally.overlapping += o.overlapping();
  tally.separate += !o.overlapping();
}

TEST(OverlapProperty, RandomPairsOfSimilarSize) {
  std::mt19937_64 rng(42);
  Tally tally;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto [a, b] = testing::random_nearby_pair(rng);
    check_pair(a, b, tally);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  // Both outcomes are well represented.
  EXPECT_GT(tally.overlapping, 1000);
  EXPECT_GT(tally.separate, 1000);
}

TEST(OverlapProperty, RandomPairsOfVeryDifferentSize) {
  std::mt19937_64 rng(43);
  Tally tally;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto [big, small] = testing::small_grain_at_large_edge(rng);
    check_pair(big, small, tally);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(tally.overlapping, 500);
  EXPECT_GT(tally.separate, 100);
}

TEST(OverlapProperty, RandomShallowContacts) {
  // The DEM regime: two corners pressed into each other by 1e-6 of their size.
  std::mt19937_64 rng(44);
  Tally tally;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto [a, b] = testing::corners_pressed(rng, 1e-6);
    check_pair(a, b, tally);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(tally.overlapping, 1900);
}

}  // namespace
}  // namespace kerf
