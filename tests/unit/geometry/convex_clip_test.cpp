// The one-walk clip (convex_clip.h) against the Sutherland-Hodgman clip it replaces on the
// common path: the same polygon to rounding, the same crossings, on the pairs the engine
// meets; and it hands every degenerate pair to Sutherland-Hodgman rather than guess.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/convex_clip.h"
#include "polygon_fixtures.h"

namespace kerf {
namespace {

struct Clipped {
  ClipOutcome outcome = ClipOutcome::kUnsure;
  OverlapPolygon polygon;
  VertexList<kMaxOverlapVertices> crossings;
  AreaCentroid shape;
};

Clipped clip_both_ways(const ConvexPolygon& a, const ConvexPolygon& b, Clipped& reference) {
  Clipped fast;
  fast.outcome = clip_convex(a.vertices(), b.vertices(), centroid(b.vertices()), fast.polygon,
                             fast.crossings);
  clip_sutherland_hodgman(a.vertices(), b.vertices(), reference.polygon, reference.crossings);
  if (fast.polygon.size() >= 3) fast.shape = area_and_centroid(fast.polygon.span());
  if (reference.polygon.size() >= 3) reference.shape = area_and_centroid(reference.polygon.span());
  return fast;
}

struct Count {
  int done = 0;
  int unsure = 0;
  int overlapping = 0;
};

// Where the walk is sure, it agrees with Sutherland-Hodgman: area to 1e-12 of itself (plus
// 1e-16 of the smaller polygon, for overlaps too small to have twelve digits), centroid to
// 1e-12 of the size, and the same number of crossings, each one of the reference's to 1e-12
// of the size.
void expect_agreement(const ConvexPolygon& a, const ConvexPolygon& b, Count& count) {
  Clipped reference;
  const Clipped fast = clip_both_ways(a, b, reference);
  if (fast.outcome == ClipOutcome::kUnsure) {
    ++count.unsure;
    return;
  }
  ++count.done;
  const double smaller = std::min(polygon_properties(a.vertices()).area, polygon_properties(b.vertices()).area);
  const double size = std::sqrt(smaller);
  EXPECT_NEAR(fast.shape.area, reference.shape.area, 1e-12 * reference.shape.area + 1e-16 * smaller);
  if (reference.shape.area <= 1e-9 * smaller) return;  // a sliver: its centroid is not defined well
  ++count.overlapping;
  EXPECT_NEAR(fast.shape.centroid.x, reference.shape.centroid.x, 1e-12 * size);
  EXPECT_NEAR(fast.shape.centroid.y, reference.shape.centroid.y, 1e-12 * size);
  ASSERT_EQ(fast.crossings.size(), reference.crossings.size());
  for (Vec2 p : fast.crossings) {
    double nearest = INFINITY;
    for (Vec2 q : reference.crossings) nearest = std::min(nearest, norm(p - q));
    EXPECT_LE(nearest, 1e-12 * size);
  }
}

TEST(ConvexClip, AgreesWithSutherlandHodgmanOnRandomPairs) {
  std::mt19937_64 rng(7);
  Count count;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto [a, b] = testing::random_nearby_pair(rng);
    expect_agreement(a, b, count);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  // General position: the walk is sure of every pair, and most overlap.
  EXPECT_EQ(count.unsure, 0);
  EXPECT_GT(count.overlapping, 1500);
}

TEST(ConvexClip, AgreesOnASmallGrainAtALargeBodysEdge) {
  std::mt19937_64 rng(8);
  Count count;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto [big, small] = testing::small_grain_at_large_edge(rng);
    expect_agreement(small, big, count);  // the engine clips the smaller by the larger
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_EQ(count.unsure, 0);
  EXPECT_GT(count.overlapping, 500);
}

TEST(ConvexClip, AgreesOnAFaceLyingNearlyFlatOnAFace) {
  // The wire-saw contact: a grain's face pressed 1e-6 of its size into the surface and tilted
  // by up to 4e-6 rad, so that in most pairs the face itself crosses the surface's edge at a
  // grazing angle (and in the others the grain's side edges do).
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Count count;
  const ConvexPolygon surface = rectangle({-3.0, -1.0}, {3.0, 0.0});
  for (int trial = 0; trial < 2000; ++trial) {
    const ConvexPolygon g0 = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    // Turn the grain so that its edge 0 faces straight down, tilted a little, and sink it.
    const Vec2 e = g0[1] - g0[0];
    const double tilt = 4e-6 * (2 * u(rng) - 1);
    const double turn = tilt - std::atan2(e.y, e.x);  // edge 0 then runs along +x: the bottom
    const ConvexPolygon g1 = g0.transformed(RigidTransform::from(turn, {}));
    double lowest = INFINITY;
    for (Vec2 p : g1) lowest = std::min(lowest, p.y);
    const ConvexPolygon grain = g1.translated({0.0, -lowest - 1e-6});
    expect_agreement(grain, surface, count);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_EQ(count.unsure, 0);
  EXPECT_GT(count.overlapping, 1900);
}

TEST(ConvexClip, CornerPressedIntoCorner) {
  std::mt19937_64 rng(10);
  Count count;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto [a, b] = testing::corners_pressed(rng, 1e-9);
    expect_agreement(a, b, count);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_EQ(count.unsure, 0);
}

TEST(ConvexClip, ContainmentEitherWay) {
  const ConvexPolygon big = testing::square({0, 0}, 10);
  const ConvexPolygon small = regular_polygon(7, 1.0, {1, 2}, 0.3);
  Clipped reference;
  Clipped fast = clip_both_ways(small, big, reference);
  ASSERT_EQ(fast.outcome, ClipOutcome::kDone);
  EXPECT_EQ(fast.polygon.size(), 7);
  EXPECT_TRUE(fast.crossings.empty());
  EXPECT_NEAR(fast.shape.area, polygon_properties(small.vertices()).area, 1e-13);
  // The large one inside: b comes back as b's own vertices.
  fast = clip_both_ways(big, small, reference);
  ASSERT_EQ(fast.outcome, ClipOutcome::kDone);
  ASSERT_EQ(fast.polygon.size(), 7);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(fast.polygon[k], small[k]);
  EXPECT_TRUE(fast.crossings.empty());
}

TEST(ConvexClip, ApartGivesNothing) {
  Clipped reference;
  // Apart along a face of b, and (the other case the walk meets) along a face of a.
  const ConvexPolygon a = testing::poly({{0, 0}, {1, 0}, {0, 1}});
  for (const ConvexPolygon& b : {testing::poly({{2, 0.5}, {3, 0.5}, {2, 1.5}}),
                                 testing::poly({{0.6, 0.6}, {2, 0.9}, {0.9, 2}})}) {
    const Clipped fast = clip_both_ways(a, b, reference);
    EXPECT_EQ(fast.outcome, ClipOutcome::kDone);
    EXPECT_TRUE(fast.polygon.empty());
    EXPECT_TRUE(reference.polygon.size() < 3);
  }
}

TEST(ConvexClip, DegenerateInputIsLeftToSutherlandHodgman) {
  const ConvexPolygon square = testing::square({0, 0}, 2);
  Clipped reference;
  // A vertex exactly on an edge line, a shared edge, and an edge through b's corner.
  EXPECT_EQ(clip_both_ways(testing::poly({{0, 1}, {1, 2}, {-1, 2}}), square, reference).outcome,
            ClipOutcome::kUnsure);
  EXPECT_EQ(clip_both_ways(testing::square({2, 0}, 2), square, reference).outcome, ClipOutcome::kUnsure);
  EXPECT_EQ(clip_both_ways(square, testing::poly({{0, 1}, {1, 2}, {-1, 2}}), reference).outcome,
            ClipOutcome::kUnsure);
}

// Near-degenerate pairs, where rounding decides which line an edge crosses first: a polygon
// against itself nudged by a few ulps (every vertex within rounding of the other's corners
// and edges), and a small polygon with a vertex within rounding of the large one's corner.
// Wherever the walk is sure, its area is Sutherland-Hodgman's to 1e-12 of the smaller polygon
// (a run sent the long way round b would be off by most of b); it may hand any of these on.
void expect_no_wrong_area(const ConvexPolygon& a, const ConvexPolygon& b, int& sure) {
  Clipped reference;
  const Clipped fast = clip_both_ways(a, b, reference);
  ASSERT_TRUE(std::isfinite(fast.shape.area));
  if (fast.outcome == ClipOutcome::kUnsure) return;
  ++sure;
  const double smaller = std::min(polygon_properties(a.vertices()).area, polygon_properties(b.vertices()).area);
  EXPECT_NEAR(fast.shape.area, reference.shape.area, 1e-12 * smaller);
  EXPECT_LE(fast.shape.area, smaller * (1 + 1e-12));
}

TEST(ConvexClip, NeverAWrongAreaOnNearlyCoincidentPolygons) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sure = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ConvexPolygon b = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const Vec2 c = centroid(b.vertices());
    // Turned by a few 1e-16 rad about the centroid, scaled by 1 + a few 1e-16, nudged by ulps.
    const double turn = 4e-16 * u(rng), scale = 1.0 + 4e-16 * u(rng);
    const Vec2 shift{2e-16 * u(rng), 2e-16 * u(rng)};
    std::vector<Vec2> v;
    for (Vec2 p : b) {
      const Vec2 r = scale * (p - c);
      v.push_back(c + shift + Vec2{r.x * std::cos(turn) - r.y * std::sin(turn), r.x * std::sin(turn) + r.y * std::cos(turn)});
    }
    if (!convex_polygon_defect(v).empty()) continue;
    const ConvexPolygon a = ConvexPolygon::trusted(v);
    expect_no_wrong_area(a, b, sure);
    expect_no_wrong_area(b, a, sure);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(sure, 1000);  // most are not handed on (3906 of 6000 calls here): the walk meets them
}

TEST(ConvexClip, NeverAWrongAreaWithAVertexAtACorner) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sure = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ConvexPolygon big = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon small0 = testing::random_convex_polygon(rng, {0, 0}, 0.05);
    // The small polygon's vertex 0 on the big one's vertex 0, give or take an ulp or two, so
    // that its edges leave b within rounding of b's corner.
    const int corner = trial % big.size();
    const Vec2 offset = big[corner] - small0[0] + Vec2{2e-16 * u(rng), 2e-16 * u(rng)};
    const ConvexPolygon small = small0.translated(offset);
    expect_no_wrong_area(small, big, sure);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(sure, 1000);  // 2606 of 3000 here
}

TEST(ConvexClip, ARunNeverGoesTheLongWayRound) {
  // Found by a search of 2 million triangles with one vertex within ~3e-16 of a corner of b and
  // the other two inside b. In these three, rounding has the triangle leave b by the corner's
  // later edge and come back by its earlier one, so a walk that trusted its lines would add
  // nearly all of b (areas 0.23, 0.55 and 0.63 for triangles of 0.0009-0.0019). The check at
  // the ends of a run catches it; the walk then hands the pair on.
  const std::vector<std::pair<ConvexPolygon, ConvexPolygon>> cases = {
      {testing::poly({{-0.71425313765003917, -0.38022310495816691}, {-0.73801755265008318, -0.39208699099702365},
                      {-0.6221357033571876, -0.40600164526221821}}),
       testing::poly({{-0.77123623960297727, -0.38277037883228271}, {-0.73801755265008295, -0.39208699099702349},
                      {-0.36770832851019369, -0.4956953707164975}, {0.74751065428931651, 0.24467240516447664},
                      {0.61110112480821921, 0.20601640820951816}})},
      {testing::poly({{0.3680305594603635, 0.037564227010163292}, {0.39163325793926773, 0.097291830491686937},
                      {0.37496079989443026, 0.21767660454070087}}),
       testing::poly({{-0.78085204761918059, -0.43310251860337684}, {0.23782738557029862, -0.28744967398707266},
                      {0.38395256309631021, -0.10221906511998366}, {0.39163325793926745, 0.097291830491687173},
                      {0.40970784256182868, 0.56714365939603117}, {-0.3246741832002642, 0.085613238793310412}})},
      {testing::poly({{0.3285203724530148, 0.21099206426526676}, {0.23068634125951232, 0.26838204595520837},
                      {0.13637522845273287, 0.28590181216313565}}),
       testing::poly({{-0.78101405717002992, 0.019607781463861843}, {-0.37246607529451087, -0.31674107958973247},
                      {-0.03383898455787894, -0.3830505714993252}, {0.60381078703799851, 0.12280133446873362},
                      {0.23068634125951232, 0.26838204595520826}, {-0.015647065086054845, 0.36430330828858776},
                      {-0.43313297457552236, 0.35223254198479426}})},
  };
  for (const auto& [triangle, b] : cases) {
    ASSERT_EQ(convex_polygon_defect(triangle.vertices()), "");
    ASSERT_EQ(convex_polygon_defect(b.vertices()), "");
    int sure = 0;
    expect_no_wrong_area(triangle, b, sure);
    // And through the kernel: never more overlap than the triangle has.
    const Overlap o = testing::overlap_of(triangle, b);
    EXPECT_LE(o.area, polygon_properties(triangle.vertices()).area * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace kerf
