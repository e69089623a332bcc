#include "geometry/sutherland_hodgman.h"

#include <utility>

namespace kerf {

namespace {

constexpr int kCapacity = kMaxOverlapVertices + 2;

// Flags of a vertex during clipping, for the crossing bookkeeping. An enum rather than a
// char type, so that stores to it cannot alias the buffer's count and the loops stay tight.
enum VertexFlags : unsigned char {
  kNone = 0,
  kEdgeOnA = 1,   // the edge from this vertex to the next lies on one of a's edges
  kCrossing = 2,  // a pass made this vertex by cutting one of a's edges
};

// The polygon being clipped, as separate coordinate arrays so that the side test of a whole
// pass is one vectorisable loop. Left uninitialised: only the first n entries are read.
struct ClipBuffer {
  double x[kCapacity];
  double y[kCapacity];
  VertexFlags flags[kCapacity];
  int n = 0;

  void push(double px, double py, VertexFlags f) {
    x[n] = px;
    y[n] = py;
    flags[n] = f;
    ++n;
  }
};

// One pass: the part of `in` left of the line c->d (inclusive) into `out`. Returns false,
// leaving `out` untouched, when all of `in` is inside already (most passes, in a contact).
// A point where a pass cuts one of a's edges and that no later pass removes lies on both
// boundaries: a crossing.
bool clip_by_line(const ClipBuffer& in, Vec2 c, Vec2 d, ClipBuffer& out) {
  const double ex = d.x - c.x, ey = d.y - c.y;
  double side[kCapacity];
  bool any_outside = false;  // an OR of comparisons, so that the loop vectorises
  for (int k = 0; k < in.n; ++k) {
    side[k] = ex * (in.y[k] - c.y) - ey * (in.x[k] - c.x);
    any_outside |= side[k] < 0.0;
  }
  if (!any_outside) return false;

  out.n = 0;
  int prev = in.n - 1;
  for (int k = 0; k < in.n; ++k) {
    const double sp = side[prev], sk = side[k];
    const bool prev_on_a = in.flags[prev] & kEdgeOnA;
    if ((sp < 0 && sk > 0) || (sp > 0 && sk < 0)) {
      // The edge prev->k crosses the line. Interpolating on the two side values is exact at
      // both ends. Entering, the new vertex starts the rest of prev's edge; leaving, a stretch
      // along the line, b's boundary.
      const double t = sp / (sp - sk);
      out.push(in.x[prev] + t * (in.x[k] - in.x[prev]), in.y[prev] + t * (in.y[k] - in.y[prev]),
               static_cast<VertexFlags>((sk > 0 && prev_on_a ? kEdgeOnA : kNone) |
                                        (prev_on_a ? kCrossing : kNone)));
    }
    if (sk >= 0) {
      int flags = in.flags[k];
      if (sk == 0) {
        // A vertex exactly on the line is kept once (no duplicate), and is itself the crossing
        // where a's boundary enters or leaves through it.
        const int after = k + 1 == in.n ? 0 : k + 1;
        if (sp < 0 && prev_on_a) flags |= kCrossing;
        if (side[after] < 0) {
          if (flags & kEdgeOnA) flags |= kCrossing;
          flags &= ~kEdgeOnA;  // what follows runs along the line
        }
      }
      out.push(in.x[k], in.y[k], static_cast<VertexFlags>(flags));
    }
    prev = k;
  }
  return true;
}

}  // namespace

void clip_sutherland_hodgman(std::span<const Vec2> a, std::span<const Vec2> b,
                             OverlapPolygon& polygon, VertexList<kMaxOverlapVertices>& crossings) {
  const int n = static_cast<int>(a.size());
  const int m = static_cast<int>(b.size());
  ClipBuffer buffers[2];
  ClipBuffer* cur = &buffers[0];
  ClipBuffer* next = &buffers[1];
  for (int i = 0; i < n; ++i) cur->push(a[i].x, a[i].y, kEdgeOnA);
  for (int j = 0; j < m && cur->n > 0; ++j) {
    if (clip_by_line(*cur, b[j], b[j + 1 == m ? 0 : j + 1], *next)) std::swap(cur, next);
  }
  polygon.clear();
  crossings.clear();
  for (int i = 0; i < cur->n; ++i) {
    const Vec2 p{cur->x[i], cur->y[i]};
    polygon.push_back(p);
    if (cur->flags[i] & kCrossing) crossings.push_back(p);
  }
}

}  // namespace kerf
