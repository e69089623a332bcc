// SeparationMemory: the remembered face changes how fast an answer comes, never the answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "polygon_fixtures.h"

namespace kerf {
namespace {

// The margin by which edge `f` of p keeps q out (> 0), or <= 0 if it does not.
double face_margin(const ConvexPolygon& p, int f, const ConvexPolygon& q) {
  const Vec2 c = p[f], e = p[(f + 1) % p.size()] - c;
  double nearest = -INFINITY;
  for (Vec2 v : q) nearest = std::max(nearest, cross(e, v - c));
  return -nearest / norm(e);
}

double remembered_margin(const ConvexPolygon& a, const ConvexPolygon& b, int face) {
  return face < a.size() ? face_margin(a, face, b) : face_margin(b, face - a.size(), a);
}

void expect_same(const Overlap& with, const Overlap& without) {
  EXPECT_EQ(with.kind, without.kind);
  EXPECT_EQ(with.area, without.area);  // to the bit
  EXPECT_EQ(with.centroid, without.centroid);
  EXPECT_EQ(with.normal, without.normal);
  EXPECT_EQ(with.normal_source, without.normal_source);
  EXPECT_EQ(with.crossing_count, without.crossing_count);
}

TEST(SeparationMemory, SameAnswerWithFreshWarmOrStaleMemory) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> any_face(-1, 40);  // includes faces no polygon has
  int apart_with_boxes = 0, remembered_hits = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon b = testing::random_convex_polygon(rng, {1.6 * u(rng), 1.6 * u(rng)}, 1.0);
    const PlacedPolygon pa = PlacedPolygon::from(a), pb = PlacedPolygon::from(b);
    const Overlap plain = compute_overlap(pa, pb);

    SeparationMemory fresh;
    expect_same(compute_overlap(pa, pb, fresh), plain);
    SeparationMemory warm = fresh;  // what the first call left
    const Overlap again = compute_overlap(pa, pb, warm);
    expect_same(again, plain);
    SeparationMemory stale{any_face(rng)};
    expect_same(compute_overlap(pa, pb, stale), plain);

    if (plain.stage != OverlapStage::kBoundingBox && plain.kind == OverlapKind::kSeparate) {
      ++apart_with_boxes;
      // Apart: a face is remembered, it separates, and none separates by more.
      ASSERT_GE(fresh.face, 0) << "trial " << trial;
      const double margin = remembered_margin(a, b, fresh.face);
      EXPECT_GT(margin, 0.0);
      for (int f = 0; f < a.size() + b.size(); ++f) {
        EXPECT_LE(remembered_margin(a, b, f), margin * (1 + 1e-12)) << "face " << f;
      }
      remembered_hits += again.stage == OverlapStage::kSeparatingAxis;
    } else if (plain.stage != OverlapStage::kBoundingBox) {
      EXPECT_EQ(fresh.face, -1);  // touching or overlapping: nothing to remember
    }
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(apart_with_boxes, 500);
  EXPECT_EQ(remembered_hits, apart_with_boxes);  // the same pair again: the face still holds
}

TEST(SeparationMemory, AFaceThatNoLongerSeparatesIsForgotten) {
  // A hexagon off the square's corner, boxes overlapping: apart, kept out only by its own face
  // between the vertices at 180 and 240 degrees (margin 0.09). Then moved in: that face no
  // longer separates, the clip runs, and nothing is kept.
  const ConvexPolygon square = testing::square({0, 0}, 2);
  SeparationMemory memory;
  const Overlap apart = compute_overlap(PlacedPolygon::from(square), PlacedPolygon::from(regular_polygon(6, 1.0, {1.7, 1.7})), memory);
  ASSERT_EQ(apart.kind, OverlapKind::kSeparate);
  ASSERT_EQ(apart.stage, OverlapStage::kSeparatingAxis);
  EXPECT_EQ(memory.face, 4 + 3);
  EXPECT_NEAR(remembered_margin(square, regular_polygon(6, 1.0, {1.7, 1.7}), memory.face),
              0.7 * std::sqrt(3.0) / 2 + 0.35 - std::sqrt(3.0) / 2, 1e-12);
  const Overlap pressed = compute_overlap(PlacedPolygon::from(square), PlacedPolygon::from(regular_polygon(6, 1.0, {1.4, 1.4})), memory);
  EXPECT_TRUE(pressed.overlapping());
  EXPECT_EQ(memory.face, -1);
}

}  // namespace
}  // namespace kerf
