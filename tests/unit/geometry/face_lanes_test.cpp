// The wide face test: its verdicts, against the scalar separating-axis tests, and compute_overlap
// with it against compute_overlap without it, to the bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "geometry/separating_axis.h"
#include "geometry/face_lanes.h"
#include "polygon_fixtures.h"

namespace kerf {
namespace {

constexpr int kMaxWide = detail::kWideMaxVertices;

bool this_cpu_has_the_wide_test() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");  // what start-up asks
#else
  return false;
#endif
}

// The lanes (start-up's table) or the same test one lane at a time (any CPU).
using TestOf = WideFaceTest (*)(int n, int m);

FaceTestVerdict verdict(const ConvexPolygon& a, const ConvexPolygon& b, TestOf test_of = wide_face_test) {
  const WideFaceTest test = test_of(a.size(), b.size());
  const PlacedPolygon pa = PlacedPolygon::from(a), pb = PlacedPolygon::from(b);
  return test(a.vertices().data(), b.vertices().data(), wide_face_margin(pa.box, pb.box));
}

void expect_same_overlap(const Overlap& with, const Overlap& without) {
  testing::expect_same_answer(with, without);
  // A pair the wide test settles skips the clip that the scalar path may have needed; nothing else moves.
  if (with.stage != without.stage) {
    EXPECT_EQ(with.stage, OverlapStage::kSeparatingAxis);
    EXPECT_EQ(without.stage, OverlapStage::kClip);
  }
}

TEST(FaceLanes, IsThereForThreeToEightVerticesOnACpuWithAvx512) {
  if (!this_cpu_has_the_wide_test()) GTEST_SKIP() << "no AVX-512 here: the scalar path runs alone";
  for (int n = 3; n <= kMaxWide; ++n) {
    for (int m = 3; m <= kMaxWide; ++m) EXPECT_NE(wide_face_test(n, m), nullptr) << n << " " << m;
  }
  for (const int other : {0, 2, kMaxWide + 1, kMaxPolygonVertices}) {
    EXPECT_EQ(wide_face_test(other, 4), nullptr) << other;
    EXPECT_EQ(wide_face_test(4, other), nullptr) << other;
  }
}

TEST(FaceLanes, OneLaneAtATimeIsThereForThreeToEightVerticesOnAnyCpu) {
  for (int n = 3; n <= kMaxWide; ++n) {
    for (int m = 3; m <= kMaxWide; ++m) EXPECT_NE(one_lane_at_a_time_face_test(n, m), nullptr) << n << " " << m;
  }
  for (const int other : {0, 2, kMaxWide + 1, kMaxPolygonVertices}) {
    EXPECT_EQ(one_lane_at_a_time_face_test(other, 4), nullptr) << other;
    EXPECT_EQ(one_lane_at_a_time_face_test(4, other), nullptr) << other;
  }
  EXPECT_STREQ(wide_face_test_path(), this_cpu_has_the_wide_test() ? "AVX-512 lanes" : "scalar path only");
}

// Random pairs of 3- to 8-gons, near each other or pressed together: each verdict is the scalar
// test's, and kUnsure comes only from pairs within rounding of touching.
void expect_verdicts_of_the_scalar_tests(TestOf test_of) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int apart = 0, crossing = 0, unsure = 0;
  int near_contact = 0;
  for (int trial = 0; trial < 24000; ++trial) {
    // The last 4000: two corners pressed together or held apart by about an ulp.
    ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0, kMaxWide);
    ConvexPolygon b = testing::random_convex_polygon(rng, {2.0 * u(rng), 2.0 * u(rng)}, 1.0, kMaxWide);
    if (trial >= 20000) {
      const testing::PolygonPair pressed = testing::corners_pressed(rng, 2e-16 * u(rng));
      if (pressed.a.size() > kMaxWide || pressed.b.size() > kMaxWide) continue;
      a = pressed.a, b = pressed.b;
      ++near_contact;
    }
    const bool scalar_apart = separated_on_any_face_axis(a.vertices(), b.vertices());
    switch (verdict(a, b, test_of)) {
      case FaceTestVerdict::kApart:
        ++apart;
        EXPECT_TRUE(scalar_apart) << "trial " << trial;
        break;
      case FaceTestVerdict::kCrossing:
        ++crossing;
        EXPECT_FALSE(scalar_apart) << "trial " << trial;
        EXPECT_FALSE(separated_along_centre_line(a.vertices(), centroid(a.vertices()), b.vertices(),
                                                 centroid(b.vertices())))
            << "trial " << trial;
        break;
      case FaceTestVerdict::kUnsure: {
        // Some face's side values came within the band (margin, in units of edge length times
        // distance) of zero: the pair is apart or overlapping by at most the band over the
        // shortest edge, plus rounding.
        ++unsure;
        const double depth = least_overlap_face(a.vertices(), b.vertices()).depth;
        double shortest = INFINITY;
        for (const ConvexPolygon* p : {&a, &b}) {
          for (int i = 0; i < p->size(); ++i) shortest = std::min(shortest, norm((*p)[(i + 1) % p->size()] - (*p)[i]));
        }
        const double margin = wide_face_margin(PlacedPolygon::from(a).box, PlacedPolygon::from(b).box);
        EXPECT_LE(std::abs(depth), 2 * margin / shortest) << "trial " << trial;
        break;
      }
    }
    if (::testing::Test::HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(apart, 3000);
  EXPECT_GT(crossing, 3000);
  // Random pairs are almost never within rounding of touching; the pressed corners nearly all are.
  EXPECT_GT(near_contact, 500);
  EXPECT_GE(unsure, near_contact * 9 / 10);
  EXPECT_LE(unsure, near_contact + 2);
}

TEST(FaceLanes, VerdictsAreTheScalarTestsAndUnsureOnlyWithinRounding) {
  if (!this_cpu_has_the_wide_test()) GTEST_SKIP() << "no AVX-512 here (the one-lane test below runs)";
  expect_verdicts_of_the_scalar_tests(wide_face_test);
}

TEST(FaceLanes, OneLaneAtATimeVerdictsAreTheScalarTestsAndUnsureOnlyWithinRounding) {
  expect_verdicts_of_the_scalar_tests(one_lane_at_a_time_face_test);
}

// The lanes compute what the one-lane test does: the same verdict on every pair, near contact
// included (where the fused operations' rounding decides).
TEST(FaceLanes, LanesGiveTheOneLaneVerdicts) {
  if (!this_cpu_has_the_wide_test()) GTEST_SKIP() << "no AVX-512 here";
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0, kMaxWide);
    ConvexPolygon b = testing::random_convex_polygon(rng, {2.0 * u(rng), 2.0 * u(rng)}, 1.0, kMaxWide);
    if (trial % 4 == 0) {
      const testing::PolygonPair pressed = testing::corners_pressed(rng, 2e-16 * u(rng));
      if (pressed.a.size() > kMaxWide || pressed.b.size() > kMaxWide) continue;
      a = pressed.a, b = pressed.b;
    }
    ASSERT_EQ(verdict(a, b), verdict(a, b, one_lane_at_a_time_face_test)) << "trial " << trial;
  }
}

// Along a face, from a gap to an overlap, through every ulp near contact: the verdict never
// contradicts the geometry, and is sure again a little way off.
void expect_near_contact_left_to_the_scalar_path(TestOf test_of) {
  const auto verdict = [test_of](const ConvexPolygon& a, const ConvexPolygon& b) {
    return kerf::verdict(a, b, test_of);
  };
  const ConvexPolygon square = testing::square({0, 0}, 2);
  const ConvexPolygon hexagon = regular_polygon(6, 1.0, {0, 0});  // a vertex at (1, 0)
  for (const double gap : {1e-6, 1e-12}) {
    EXPECT_EQ(verdict(square, hexagon.translated({2.0 + gap, 0.3})), FaceTestVerdict::kApart) << gap;
    EXPECT_EQ(verdict(square, hexagon.translated({2.0 - gap, 0.3})), FaceTestVerdict::kCrossing) << gap;
  }
  for (int ulps = -8; ulps <= 8; ++ulps) {
    const double x = 2.0 + ulps * 4.440892098500626e-16;  // ulp of 2
    EXPECT_EQ(verdict(square, hexagon.translated({x, 0.3})), FaceTestVerdict::kUnsure) << ulps;
  }
  // The same at the scale of a grain, 10 um, far from the frame's origin (1 mm).
  const double s = 1e-5;
  const ConvexPolygon small_square = testing::square({1e-3, 0}, 2 * s);
  const ConvexPolygon small_hexagon = regular_polygon(6, s, {1e-3 + 2 * s, 0.3 * s});
  EXPECT_EQ(verdict(small_square, small_hexagon), FaceTestVerdict::kUnsure);
  EXPECT_EQ(verdict(small_square, small_hexagon.translated({1e-9 * s, 0})), FaceTestVerdict::kApart);
  EXPECT_EQ(verdict(small_square, small_hexagon.translated({-1e-9 * s, 0})), FaceTestVerdict::kCrossing);
}

TEST(FaceLanes, NearContactIsLeftToTheScalarPath) {
  if (!this_cpu_has_the_wide_test()) GTEST_SKIP() << "no AVX-512 here (the one-lane test below runs)";
  expect_near_contact_left_to_the_scalar_path(wide_face_test);
}

TEST(FaceLanes, OneLaneAtATimeLeavesNearContactToTheScalarPath) {
  expect_near_contact_left_to_the_scalar_path(one_lane_at_a_time_face_test);
}

// compute_overlap gives the same, to the bit, with the wide test and without it: on random
// pairs of every size, pairs of very different size, corners pressed to an ulp, the degenerate
// cases, and polygons past eight vertices (which only the scalar path takes).
// `wide`: the table compute_overlap finds while the pairs are settled (start-up's, or the
// one-lane test's). Returns how many pairs the wide verdict settled without the clip.
template <class Wide>
int expect_compute_overlap_the_same_with_and_without() {
  std::mt19937_64 rng(32);
  std::vector<testing::PolygonPair> pairs;
  for (int k = 0; k < 3000; ++k) pairs.push_back(testing::random_nearby_pair(rng));
  for (int k = 0; k < 500; ++k) pairs.push_back(testing::small_grain_at_large_edge(rng));
  for (const double depth : {1e-3, 1e-9, 1e-15, 0.0, -1e-15, -1e-9}) {
    for (int k = 0; k < 100; ++k) pairs.push_back(testing::corners_pressed(rng, depth));
  }
  const ConvexPolygon square = testing::square({0, 0}, 2);
  pairs.push_back({square, testing::square({2, 0}, 2)});          // a shared edge
  pairs.push_back({square, testing::square({2, 0.5}, 2)});        // part of one
  pairs.push_back({square, square});                              // identical
  pairs.push_back({square, regular_polygon(6, 1.0, {2, 0})});     // a vertex on an edge
  pairs.push_back({square, regular_polygon(5, 0.1, {0.2, 0})});   // one inside the other
  pairs.push_back({square, regular_polygon(16, 0.5, {1.2, 0})});  // sixteen vertices
  int settled_wide = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const PlacedPolygon a = PlacedPolygon::from(pairs[k].a), b = PlacedPolygon::from(pairs[k].b);
    Overlap with;
    {
      [[maybe_unused]] const Wide wide;
      with = compute_overlap(a, b);
    }
    Overlap without;
    {
      const ScalarPathOnly scalar;
      without = compute_overlap(a, b);
    }
    expect_same_overlap(with, without);
    settled_wide += with.stage != without.stage;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "pair " << k;
      break;
    }
  }
  return settled_wide;
}

struct StartUpTable {};  // the table as start-up left it

TEST(FaceLanes, ComputeOverlapIsTheSameWithAndWithoutIt) {
  const int settled_wide = expect_compute_overlap_the_same_with_and_without<StartUpTable>();
  if (this_cpu_has_the_wide_test()) {
    EXPECT_GT(settled_wide, 100);  // the clip skipped, for pairs the centre line misses
  } else {
    EXPECT_EQ(settled_wide, 0);  // no wide test here: the scalar path alone, both times
  }
}

// compute_overlap's branch that takes a wide verdict, on any CPU: with the one-lane test in the
// lanes' place, the same answers to the bit as the scalar path alone.
TEST(FaceLanes, ComputeOverlapIsTheSameWithTheOneLaneTestInTheLanesPlace) {
  const int settled_wide = expect_compute_overlap_the_same_with_and_without<OneLaneAtATimeForTheLanes>();
  EXPECT_GT(settled_wide, 100);
}

}  // namespace
}  // namespace kerf
