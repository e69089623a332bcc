// Separating-axis tests for convex polygons.
//
#pragma once

#include <span>

#include "kerf/geometry/vec2.h"

namespace kerf {

// True only if the axis through the two centres separates a from b (`center_a`, `center_b`
// are points inside each polygon). Cheap, and it settles most pairs whose boxes overlap but
// whose polygons do not; the clip settles the rest exactly.
bool separated_along_centre_line(std::span<const Vec2> a, Vec2 center_a,
                                 std::span<const Vec2> b, Vec2 center_b);

// True if every vertex of q is strictly outside p's edge p[edge] -> p[edge + 1]. The detail form
// with kMoved is for polygons held in their own frames (remembered_face_separates): every vertex
// is first moved by its polygon's offset, the sum ConvexPolygon::translated forms, so that the
// verdict is the one on translated copies. Inline: it is the whole of a remembered reject, which
// a call layer made 50 % slower.
namespace detail {
template <bool kMoved>
[[gnu::always_inline]] inline bool face_separates(std::span<const Vec2> p, Vec2 p_offset, int edge,
                                                  std::span<const Vec2> q, Vec2 q_offset) {
  const auto moved = [](Vec2 v, Vec2 offset) {
    if constexpr (kMoved) return v + offset;
    return v;
  };
  const int n = static_cast<int>(p.size());
  const Vec2 c = moved(p[edge], p_offset), e = moved(p[edge + 1 == n ? 0 : edge + 1], p_offset) - c;
  for (Vec2 v : q) {
    if (cross(e, moved(v, q_offset) - c) >= 0.0) return false;
  }
  return true;
}
}  // namespace detail

inline bool face_separates(std::span<const Vec2> p, int edge, std::span<const Vec2> q) {
  return detail::face_separates<false>(p, {}, edge, q, {});
}

// The full test over every face normal of both polygons: true iff they are strictly apart.
bool separated_on_any_face_axis(std::span<const Vec2> a, std::span<const Vec2> b);

// The face (over both polygons) along which a and b overlap least: a's edges numbered 0 to
// n - 1, then b's n to n + m - 1; its normal (unit, oriented from a towards b); and the
// overlap along it, negative when that face separates them (then by the widest margin).
struct LeastOverlapFace {
  int face = 0;
  Vec2 normal;
  double depth = 0.0;
};
LeastOverlapFace least_overlap_face(std::span<const Vec2> a, std::span<const Vec2> b);

// The normal of least_overlap_face, with its depth: the classic collision-detection normal.
Vec2 minimum_penetration_axis(std::span<const Vec2> a, std::span<const Vec2> b, double* depth);

}  // namespace kerf
