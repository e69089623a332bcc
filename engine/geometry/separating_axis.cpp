#include "geometry/separating_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kerf {

namespace {

// Outward normal (not normalised) of the counter-clockwise edge p->q.
constexpr Vec2 outward_normal(Vec2 p, Vec2 q) { return {q.y - p.y, p.x - q.x}; }

using Pair = double __attribute__((vector_size(16)));
using PairIndex = long long __attribute__((vector_size(16)));

// Lanes {a[I], b[J]} of the four of a and b (0, 1: a's; 2, 3: b's), in GCC's spelling or in
// clang's (the fuzz build's compiler): the same shuffle.
template <int I, int J>
[[gnu::always_inline]] inline Pair shuffle(Pair a, Pair b) {
#if defined(__clang__)
  return __builtin_shufflevector(a, b, I, J);
#else
  return __builtin_shuffle(a, b, PairIndex{I, J});
#endif
}

// The largest (kLargest) or smallest projection on d of the vertices, two vertices a step:
// lanes {x_k, x_k+1} and {y_k, y_k+1}, each projection the bits of dot() (x d.x + y d.y).
// Inlined at every call: out of line, its lanes went through memory (+10 ns a pair).
template <bool kLargest>
[[gnu::always_inline]] inline double extreme_projection(std::span<const Vec2> poly, Vec2 d) {
  const int n = static_cast<int>(poly.size());
  const Pair dx = {d.x, d.x}, dy = {d.y, d.y};
  const auto lanes = [&](int k) {  // vertices k and k + 1 (k again when k is the last)
    const Pair p = {poly[k].x, poly[k].y};
    const Pair q = k + 1 < n ? Pair{poly[k + 1].x, poly[k + 1].y} : p;
    return shuffle<0, 2>(p, q) * dx + shuffle<1, 3>(p, q) * dy;
  };
  Pair e = lanes(0);
  for (int k = 2; k < n; k += 2) {
    const Pair v = lanes(k);
    e = kLargest ? (v > e ? v : e) : (v < e ? v : e);
  }
  return kLargest ? std::max(e[0], e[1]) : std::min(e[0], e[1]);
}

}  // namespace

bool separated_along_centre_line(std::span<const Vec2> a, Vec2 center_a,
                                 std::span<const Vec2> b, Vec2 center_b) {
  const Vec2 d = center_b - center_a;
  return extreme_projection<true>(a, d) < extreme_projection<false>(b, d);
}

bool separated_on_any_face_axis(std::span<const Vec2> a, std::span<const Vec2> b) {
  for (int i = 0; i < static_cast<int>(a.size()); ++i) {
    if (face_separates(a, i, b)) return true;
  }
  for (int j = 0; j < static_cast<int>(b.size()); ++j) {
    if (face_separates(b, j, a)) return true;
  }
  return false;
}

LeastOverlapFace least_overlap_face(std::span<const Vec2> a, std::span<const Vec2> b) {
  // Compare overlap^2 / |normal|^2 cross-multiplied (|normal|^2 > 0): no division in the
  // loop (twelve of them were a tenth of an overlapping pair's time), and only the winning
  // axis needs a square root.
  double best_signed_square = std::numeric_limits<double>::infinity();  // of the overlap
  double best_norm2 = 1.0;
  double best_overlap = 0.0;
  Vec2 best{0.0, 1.0};
  int best_face = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const auto p = pass == 0 ? a : b;
    const auto q = pass == 0 ? b : a;
    const int n = static_cast<int>(p.size());
    for (int i = 0; i < n; ++i) {
      const Vec2 normal = outward_normal(p[i], p[i + 1 == n ? 0 : i + 1]);
      const double overlap = dot(normal, p[i]) - extreme_projection<false>(q, normal);
      const double signed_square = std::copysign(overlap * overlap, overlap);
      const double n2 = norm2(normal);
      if (signed_square * best_norm2 < best_signed_square * n2) {
        best_signed_square = signed_square;
        best_norm2 = n2;
        best_overlap = overlap;
        best = pass == 0 ? normal : -normal;  // outward from a points to b; from b, reverse
        best_face = pass == 0 ? i : static_cast<int>(a.size()) + i;
      }
    }
  }
  const double length = norm(best);
  return {best_face, (1.0 / length) * best, best_overlap / length};
}

Vec2 minimum_penetration_axis(std::span<const Vec2> a, std::span<const Vec2> b, double* depth) {
  const LeastOverlapFace least = least_overlap_face(a, b);
  if (depth != nullptr) *depth = least.depth;
  return least.normal;
}

}  // namespace kerf
