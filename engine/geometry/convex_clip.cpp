#include "geometry/convex_clip.h"

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace kerf {

namespace {

using Mask = std::uint32_t;  // one bit per edge of b (at most 16)
using Pair = double __attribute__((vector_size(16)));
using PairMask = long long __attribute__((vector_size(16)));

// Bit 0 and bit 1: the sign bits of the two lanes.
inline Mask sign_bits(Pair v) {
#if defined(__SSE2__)
  return static_cast<Mask>(_mm_movemask_pd(reinterpret_cast<__m128d>(v)));
#else
  return static_cast<Mask>(std::signbit(v[0])) | (static_cast<Mask>(std::signbit(v[1])) << 1);
#endif
}

// b's edge lines, two at a time: lane 0 holds line j, lane 1 line j + 1 (an odd count is
// padded by repeating the last line, whose bits are masked off). Written as whole pairs: the
// table loop reads them as pairs, and a pair read from two scalar stores would stall.
struct EdgeLines {
  Pair x[kMaxPolygonVertices / 2], y[kMaxPolygonVertices / 2];    // the edge's start
  Pair ex[kMaxPolygonVertices / 2], ey[kMaxPolygonVertices / 2];  // start to end
  int pairs = 0;
  Mask valid = 0;

  explicit EdgeLines(std::span<const Vec2> b) {
    const int m = static_cast<int>(b.size());
    const auto vertex = [&](int j) { return b[j < m ? j : j - m]; };
    pairs = (m + 1) / 2;
    for (int p = 0; p < pairs; ++p) {
      const int j = 2 * p;
      const Vec2 c0 = vertex(j), c1 = j + 1 < m ? vertex(j + 1) : c0;
      const Vec2 d0 = vertex(j + 1), d1 = j + 1 < m ? vertex(j + 2) : d0;
      x[p] = Pair{c0.x, c1.x};
      y[p] = Pair{c0.y, c1.y};
      ex[p] = Pair{d0.x, d1.x} - x[p];
      ey[p] = Pair{d0.y, d1.y} - y[p];
    }
    valid = (Mask{1} << m) - 1;
  }
};

// Where a point lies relative to a convex polygon.
enum class Location { kInside, kOutside, kOnBoundary };

Location locate(Vec2 p, std::span<const Vec2> poly) {
  const int n = static_cast<int>(poly.size());
  bool on_boundary = false;
  for (int i = 0; i < n; ++i) {
    const Vec2 c = poly[i], d = poly[i + 1 == n ? 0 : i + 1];
    const double side = (d.x - c.x) * (p.y - c.y) - (d.y - c.y) * (p.x - c.x);
    if (side < 0.0) return Location::kOutside;
    on_boundary |= side == 0.0;
  }
  return on_boundary ? Location::kOnBoundary : Location::kInside;
}

}  // namespace

ClipOutcome clip_convex(std::span<const Vec2> a, std::span<const Vec2> b, Vec2 b_inside,
                        OverlapPolygon& polygon, VertexList<kMaxOverlapVertices>& crossings) {
  const int n = static_cast<int>(a.size());
  const int m = static_cast<int>(b.size());
  polygon.clear();
  crossings.clear();

  // side[i][j]: the side of a_i to b's edge line j, > 0 inside (left of the edge), the same
  // expression as the Sutherland-Hodgman pass uses. outside[i]: the lines that a_i is outside,
  // read straight off the sign bits (a -0 would count as outside, but any zero is caught
  // first, by the smallest |side|).
  const EdgeLines lines(b);
  Pair side[kMaxPolygonVertices][kMaxPolygonVertices / 2];  // lanes as in EdgeLines
  Mask outside[kMaxPolygonVertices];
  Mask outside_all = lines.valid;
  const PairMask magnitude_bits = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  Pair smallest = {INFINITY, INFINITY};
  for (int i = 0; i < n; ++i) {
    const Pair ax = {a[i].x, a[i].x}, ay = {a[i].y, a[i].y};
    Mask out = 0;
    for (int p = 0; p < lines.pairs; ++p) {
      const Pair s = lines.ex[p] * (ay - lines.y[p]) - lines.ey[p] * (ax - lines.x[p]);
      side[i][p] = s;
      out |= sign_bits(s) << (2 * p);
      const Pair magnitude = reinterpret_cast<Pair>(reinterpret_cast<PairMask>(s) & magnitude_bits);
      smallest = magnitude < smallest ? magnitude : smallest;
    }
    outside[i] = out & lines.valid;
    outside_all &= outside[i];
  }
  // A vertex of a exactly on a line of b: degenerate (the padding lane repeats a real line).
  if (smallest[0] == 0.0 || smallest[1] == 0.0) return ClipOutcome::kUnsure;
  // All of a outside one line of b: apart (the separating axis is that edge's normal).
  if (outside_all != 0) return ClipOutcome::kDone;

  // The run of b's vertices from the line a left b by (on a's edge `exit_edge`) to the line it
  // enters by again (on `entry_edge`). Rounding can pick the wrong one of two lines that a
  // crosses near a corner of b. That moves the run by that corner, harmlessly (it is within an
  // ulp of a's edge), except when it sends the run the long way round b. The run then starts
  // at the corner's successor, which b's edge reaches only after leaving a through the entry
  // edge's line, and ends at its predecessor, outside the exit edge's line; a true run is
  // inside a, so inside both lines. Two cross products catch it, and the walk gives up.
  const auto inside_edge_line = [&](Vec2 p, int edge) {
    const Vec2 c = a[edge], d = a[edge + 1 == n ? 0 : edge + 1];
    return (d.x - c.x) * (p.y - c.y) - (d.y - c.y) * (p.x - c.x) > 0.0;
  };
  const auto emit_run = [&](int from_line, int exit_edge, int to_line, int entry_edge) {
    if (to_line == from_line) return true;
    const int count = to_line > from_line ? to_line - from_line : to_line - from_line + m;
    const int first = from_line + 1 == m ? 0 : from_line + 1;
    if (polygon.size() + count > kMaxOverlapVertices) return false;
    if (!inside_edge_line(b[first], entry_edge) || !inside_edge_line(b[to_line], exit_edge)) return false;
    for (int k = 0, j = first; k < count; ++k, j = j + 1 == m ? 0 : j + 1) polygon.push_back(b[j]);
    return true;
  };

  int first_entry_line = -1, first_entry_edge = -1, last_exit_line = -1, last_exit_edge = -1;
  for (int i = 0; i < n; ++i) {
    const int k = i + 1 == n ? 0 : i + 1;
    const Mask vi = outside[i], vk = outside[k];
    if (vi == 0) polygon.push_back(a[i]);
    if ((vi & vk) != 0 || (vi | vk) == 0) continue;  // wholly outside one line, or wholly inside
    // Cyrus-Beck: the edge is inside b from the last line it enters by to the first it leaves by.
    // t is in [0, 1] (a quotient of opposite signs), so the first line always sets the bound.
    double t_in = -1.0, t_out = 2.0;
    int line_in = -1, line_out = -1;
    for (Mask bits = vi; bits != 0; bits &= bits - 1) {
      const int j = std::countr_zero(bits);
      const double s0 = side[i][j / 2][j % 2], s1 = side[k][j / 2][j % 2];  // s0 < 0 < s1
      const double t = s0 / (s0 - s1);
      if (t > t_in) t_in = t, line_in = j;
    }
    for (Mask bits = vk; bits != 0; bits &= bits - 1) {
      const int j = std::countr_zero(bits);
      const double s0 = side[i][j / 2][j % 2], s1 = side[k][j / 2][j % 2];  // s1 < 0 < s0
      const double t = s0 / (s0 - s1);
      if (t < t_out) t_out = t, line_out = j;
    }
    if (vi != 0 && vk != 0) {  // both ends outside b
      if (t_in == t_out) return ClipOutcome::kUnsure;  // through a corner of b: a touch
      if (t_in > t_out) continue;                      // past b
    }
    if (vi != 0) {
      if (last_exit_line >= 0) {
        if (!emit_run(last_exit_line, last_exit_edge, line_in, i)) return ClipOutcome::kUnsure;
      } else {
        first_entry_line = line_in;
        first_entry_edge = i;
      }
      const Vec2 p{a[i].x + t_in * (a[k].x - a[i].x), a[i].y + t_in * (a[k].y - a[i].y)};
      if (polygon.size() >= kMaxOverlapVertices) return ClipOutcome::kUnsure;
      polygon.push_back(p);
      crossings.push_back(p);
    }
    if (vk != 0) {
      const Vec2 p{a[i].x + t_out * (a[k].x - a[i].x), a[i].y + t_out * (a[k].y - a[i].y)};
      if (polygon.size() >= kMaxOverlapVertices) return ClipOutcome::kUnsure;
      polygon.push_back(p);
      crossings.push_back(p);
      last_exit_line = line_out;
      last_exit_edge = i;
    }
  }
  if (first_entry_line >= 0) {
    if (last_exit_line < 0 || !emit_run(last_exit_line, last_exit_edge, first_entry_line, first_entry_edge)) {
      return ClipOutcome::kUnsure;
    }
  }
  if (!polygon.empty()) return ClipOutcome::kDone;

  // No edge of a meets b: b lies wholly inside a, or they are apart.
  switch (locate(b_inside, a)) {
    case Location::kInside:
      for (Vec2 v : b) polygon.push_back(v);
      return ClipOutcome::kDone;
    case Location::kOutside:
      return ClipOutcome::kDone;
    case Location::kOnBoundary:
      break;
  }
  return ClipOutcome::kUnsure;
}

}  // namespace kerf
