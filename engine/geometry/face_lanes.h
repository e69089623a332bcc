// The separating-axis test over every face of both polygons at once, in AVX-512 lanes: the cold
// reject of a pair whose boxes overlap (BM_RejectPair), where the centre line alone settles
// only 72 % of the pairs and the clip's side table the rest at several times the cost.
//
// A face of one polygon separates the pair if every vertex of the other lies strictly outside
// its line. The lanes hold one polygon's faces (up to 8; a smaller polygon repeats its first
// ones), and each vertex of the other is tested against all of them in two fused
// multiply-adds. Fused operations round differently from the rest of the kernel, so the test
// decides only outside a band of rounding around zero and leaves the pairs in it to the
// scalar path (centre line, then clip), which then answers as it always has. Whichever path a
// pair takes, compute_overlap's answer is the same to the bit: on a machine without AVX-512,
// or for a polygon of more than 8 vertices, there is simply no wide test.
//
// Cost (kerf-bench, Zen 5): 9.6 ns a rejected pair, box test included, against 22 ns by the
// scalar path alone. The lanes' 28 multiply-adds a pair of hexagons are the bound.
#pragma once

#include <algorithm>
#include <cstring>
#include <limits>

#include "kerf/geometry/aabb.h"
#include "kerf/geometry/vec2.h"

namespace kerf {

enum class FaceTestVerdict {
  kApart,     // a face separates them, by more than rounding could move
  kCrossing,  // no face does: every face has a vertex of the other inside it by more than rounding
  kUnsure,    // within rounding of one of the two: the scalar path decides
};

// a and b: the vertices of two convex counter-clockwise polygons; margin from wide_face_margin.
using WideFaceTest = FaceTestVerdict (*)(const Vec2* a, const Vec2* b, double margin);

namespace detail {
inline constexpr int kWideMinVertices = 3, kWideMaxVertices = 8;
inline constexpr int kWideCounts = kWideMaxVertices - kWideMinVertices + 1;
// One test per pair of vertex counts; all null until start-up has found AVX-512 on this CPU
// (a call before that finds null and takes the scalar path, which is as right).
extern WideFaceTest wide_face_tests[kWideCounts][kWideCounts];
}  // namespace detail

namespace detail {
// For tests and benchmarks: the table of wide tests, saved while one lives and put back after;
// ScalarPathOnly and OneLaneAtATimeForTheLanes fill it in between.
class SavedWideFaceTests {
 public:
  SavedWideFaceTests() { std::memcpy(saved_, wide_face_tests, sizeof saved_); }
  ~SavedWideFaceTests() { std::memcpy(wide_face_tests, saved_, sizeof saved_); }
  SavedWideFaceTests(const SavedWideFaceTests&) = delete;
  SavedWideFaceTests& operator=(const SavedWideFaceTests&) = delete;

 private:
  WideFaceTest saved_[kWideCounts][kWideCounts];
};
}  // namespace detail

// For tests and benchmarks: while one lives, no wide test is found, as on a CPU without AVX-512,
// and compute_overlap takes the scalar path alone.
class ScalarPathOnly : detail::SavedWideFaceTests {
 public:
  ScalarPathOnly() { std::memset(detail::wide_face_tests, 0, sizeof detail::wide_face_tests); }
};

// The same test face by face with std::fma: the lanes' arithmetic to the bit (a lane past a
// polygon's last face repeats one of its faces, which changes no verdict), on any CPU, and
// some times slower than the scalar path, so compute_overlap never uses it unasked. It is how
// the lanes' verdicts and compute_overlap's branch that takes a wide verdict are tested on a
// CPU without AVX-512. Null for a count outside 3 to 8, as wide_face_test.
WideFaceTest one_lane_at_a_time_face_test(int n, int m);

// For tests: while one lives, compute_overlap takes one_lane_at_a_time_face_test where it
// would take the lanes, on any CPU.
class OneLaneAtATimeForTheLanes : detail::SavedWideFaceTests {
 public:
  OneLaneAtATimeForTheLanes() {
    for (int i = 0; i < detail::kWideCounts; ++i) {
      for (int j = 0; j < detail::kWideCounts; ++j) {
        detail::wide_face_tests[i][j] =
            one_lane_at_a_time_face_test(i + detail::kWideMinVertices, j + detail::kWideMinVertices);
      }
    }
  }
};

// Which test start-up chose on this CPU, for the logs: "AVX-512 lanes" or "scalar path only".
const char* wide_face_test_path();

// The test for polygons of n and m vertices, or null: no AVX-512 here, or a count above 8.
inline WideFaceTest wide_face_test(int n, int m) {
  const unsigned i = static_cast<unsigned>(n - detail::kWideMinVertices);
  const unsigned j = static_cast<unsigned>(m - detail::kWideMinVertices);
  return i < detail::kWideCounts && j < detail::kWideCounts ? detail::wide_face_tests[i][j] : nullptr;
}

// The band of rounding for polygons inside these boxes: 256 eps R^2, R the largest coordinate
// magnitude of either box. A side value (the cross product of an edge, at most 4R long in
// |x|+|y|, with a vertex offset) is off by at most ~5 eps R |edge| in the fused form and ~3 eps
// R |edge| in the kernel's; and a pair the centre line separates within its rounding has a
// face along which it overlaps by at most ~16 eps R^2 (the least overlap of two convex
// polygons is along a face normal). So a verdict outside the band is the scalar path's too.
inline double wide_face_margin(const Aabb& a, const Aabb& b) {
  // max(|lo|, |hi|) is max(-lo, hi), as lo <= hi; a tree of maxima, as this is on every cold pair's path.
  const double ra = std::max(std::max(-a.lo.x, a.hi.x), std::max(-a.lo.y, a.hi.y));
  const double rb = std::max(std::max(-b.lo.x, b.hi.x), std::max(-b.lo.y, b.hi.y));
  const double r = std::max(ra, rb);
  return 256.0 * std::numeric_limits<double>::epsilon() * r * r;
}

}  // namespace kerf
