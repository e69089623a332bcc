#include "physics/fracture/surface_cut.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {

namespace {

// A polygon of P cut by up to 16 lines gains at most one vertex per line: 16 + 16.
constexpr int kRingCapacity = 2 * kMaxPolygonVertices + 4;
// Vertices closer than this, relative to the piece's extent, are merged (the validator's
// limit is 1e-12); turns whose sine is below this are removed (the validator's limit 1e-10).
constexpr double kCoincidentRelative = 1e-11;
constexpr double kMinTurnSine = 1e-9;
// A vertex within this distance of a cutting line, relative to the fragment's extent, is on
// the line: it goes to both sides and makes no crossing point next to itself. One tolerance
// per event, so that neighbours classify a shared vertex alike.
constexpr double kSnapRelative = 1e-12;

// A polygon being cut: its vertices and, for each, the index of the input polygon's vertex it
// is (its world coordinates are taken from there) or -1 for a new crossing point.
struct Ring {
  int n = 0;
  Vec2 p[kRingCapacity];
  int source[kRingCapacity];

  void push(Vec2 q, int s) {
    assert(n < kRingCapacity);
    p[n] = q;
    source[n] = s;
    ++n;
  }
  void erase(int i) {
    for (int k = i; k + 1 < n; ++k) {
      p[k] = p[k + 1];
      source[k] = source[k + 1];
    }
    --n;
  }
  std::span<const Vec2> span() const { return {p, static_cast<size_t>(n)}; }
};

double ring_area(const Ring& r) { return r.n < 3 ? 0.0 : signed_area(r.span()); }

double extent_of(std::span<const Vec2> v) {
  const Aabb box = bounding_box(v);
  return std::max(box.width(), box.height());
}

enum class SplitResult { kAllInside, kAllOutside, kSplit };

bool lexicographically_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// `in` split by the line c -> d into the part on its left (`inside`, the fragment's side) and
// on its right (`outside`). Both parts are written only for kSplit.
SplitResult split_by_line(const Ring& in, Vec2 c, Vec2 d, double snap_distance, Ring& inside, Ring& outside) {
  const Vec2 e = d - c;
  const double snap = snap_distance * norm(e);
  double side[kRingCapacity];
  bool any_inside = false, any_outside = false;
  for (int k = 0; k < in.n; ++k) {
    double s = cross(e, in.p[k] - c);
    if (std::abs(s) <= snap) s = 0.0;
    side[k] = s;
    any_inside |= s > 0.0;
    any_outside |= s < 0.0;
  }
  if (!any_outside) return SplitResult::kAllInside;
  if (!any_inside) return SplitResult::kAllOutside;
  inside.n = outside.n = 0;
  int prev = in.n - 1;
  for (int k = 0; k < in.n; ++k) {
    const double sp = side[prev], sk = side[k];
    if ((sp < 0.0 && sk > 0.0) || (sp > 0.0 && sk < 0.0)) {
      // From the lexicographically smaller endpoint, so that a neighbour walking the shared
      // edge the other way computes the same point.
      Vec2 a = in.p[prev], b = in.p[k];
      double sa = sp, sb = sk;
      if (lexicographically_less(b, a)) {
        std::swap(a, b);
        std::swap(sa, sb);
      }
      const Vec2 x = a + (sa / (sa - sb)) * (b - a);
      inside.push(x, -1);
      outside.push(x, -1);
    }
    if (sk >= 0.0) inside.push(in.p[k], in.source[k]);
    if (sk <= 0.0) outside.push(in.p[k], in.source[k]);
    prev = k;
  }
  return SplitResult::kSplit;
}

// Removes coincident, collinear and (by rounding) reflex vertices until none is left.
void clean(Ring& r) {
  bool changed = true;
  while (changed && r.n >= 3) {
    changed = false;
    const double close = kCoincidentRelative * extent_of(r.span());
    for (int i = 0; i < r.n && !changed; ++i) {
      const int j = i + 1 == r.n ? 0 : i + 1;
      if (norm(r.p[j] - r.p[i]) <= close) {
        // Keep a vertex of the input polygon rather than a new point: neighbours share it.
        r.erase(r.source[i] < 0 ? i : j);
        changed = true;
      }
    }
    for (int i = 0; i < r.n && !changed && r.n >= 3; ++i) {
      const Vec2 e0 = r.p[i] - r.p[(i + r.n - 1) % r.n];
      const Vec2 e1 = r.p[(i + 1) % r.n] - r.p[i];
      if (cross(e0, e1) <= kMinTurnSine * norm(e0) * norm(e1)) {
        r.erase(i);
        changed = true;
      }
    }
  }
  if (r.n < 3) r.n = 0;
}

// The ring in the world frame: input vertices exactly, new points translated once.
Ring to_world(const Ring& local, std::span<const Vec2> input, Vec2 origin) {
  Ring w;
  for (int i = 0; i < local.n; ++i) {
    w.push(local.source[i] >= 0 ? input[local.source[i]] : local.p[i] + origin, local.source[i]);
  }
  return w;
}

struct Emitted {
  double area_lost = 0.0;  // by clean-up of the parts of a split, m^2
  int invalid = 0;
  double invalid_area = 0.0;
};

// A clean world ring into convex polygons of at most 16 vertices, split along diagonals.
void emit(const Ring& r, std::vector<ConvexPolygon>& out, Emitted& tally) {
  if (r.n <= kMaxPolygonVertices) {
    if (convex_polygon_defect(r.span()).empty()) {
      out.push_back(ConvexPolygon::trusted(r.span()));
    } else {
      ++tally.invalid;
      tally.invalid_area += ring_area(r);
    }
    return;
  }
  // Two halves sharing the diagonal from vertex 0 to vertex k.
  const int k = r.n / 2;
  Ring a, b;
  for (int i = 0; i <= k; ++i) a.push(r.p[i], r.source[i]);
  for (int i = k; i < r.n; ++i) b.push(r.p[i], r.source[i]);
  b.push(r.p[0], r.source[0]);
  for (Ring* part : {&a, &b}) {
    const double before = ring_area(*part);
    clean(*part);
    tally.area_lost += before - ring_area(*part);
    if (part->n >= 3) emit(*part, out, tally);
  }
}

std::string describe(int index, const std::string& defect) {
  return "cut_surface: surface polygon " + std::to_string(index) + ": " + defect;
}

}  // namespace

void validate_surface_cut_parameters(const SurfaceCutParameters& p) {
  if (!(std::isfinite(p.sliver_area) && p.sliver_area >= 0.0)) {
    throw std::invalid_argument("surface cut parameters: sliver_area = " + format_number(p.sliver_area) +
                                " m^2 is out of range; allowed [0, inf) m^2");
  }
}

SurfaceCut cut_surface(std::span<const ConvexPolygon> surface, const Fragment& fragment,
                       const SurfaceCutParameters& parameters) {
  validate_surface_cut_parameters(parameters);
  if (!is_finite(fragment.origin)) {
    throw std::invalid_argument("cut_surface: fragment origin (" + format_number(fragment.origin.x) + ", " +
                                format_number(fragment.origin.y) + ") is not finite");
  }
  const std::span<const Vec2> f = fragment.shape.vertices();
  if (const std::string defect = convex_polygon_defect(f); !defect.empty()) {
    throw std::invalid_argument("cut_surface: fragment: " + defect);
  }
  const int m = static_cast<int>(f.size());
  const Vec2 origin = fragment.origin;
  const Aabb fragment_box = bounding_box(fragment.world_polygon().vertices());
  const double snap_distance = kSnapRelative * extent_of(f);

  SurfaceCut out;
  out.surface.reserve(surface.size() + 4);
  out.parent.reserve(surface.size() + 4);
  for (int index = 0; index < static_cast<int>(surface.size()); ++index) {
    const ConvexPolygon& polygon = surface[index];
    if (polygon.size() < kMinPolygonVertices) {
      throw std::invalid_argument(describe(index, convex_polygon_defect(polygon.vertices())));
    }
    const std::span<const Vec2> v = polygon.vertices();
    auto keep = [&] {
      out.surface.push_back(polygon);
      out.parent.push_back(index);
    };
    if (!overlaps(bounding_box(v), fragment_box)) {
      keep();
      continue;
    }
    if (const std::string defect = convex_polygon_defect(v); !defect.empty()) {
      throw std::invalid_argument(describe(index, defect));
    }

    // Split in the fragment's frame, edge by edge.
    Ring rest;
    for (int i = 0; i < polygon.size(); ++i) rest.push(v[i] - origin, i);
    Ring pieces[kMaxPolygonVertices];
    int piece_count = 0;
    bool apart = false;
    for (int j = 0; j < m && !apart; ++j) {
      Ring inside, outside;
      switch (split_by_line(rest, f[j], f[j + 1 == m ? 0 : j + 1], snap_distance, inside, outside)) {
        case SplitResult::kAllInside:
          break;
        case SplitResult::kAllOutside:
          apart = true;  // touching at most: no common area
          break;
        case SplitResult::kSplit:
          pieces[piece_count++] = outside;
          rest = inside;
          break;
      }
    }
    const double removed_here = apart ? 0.0 : ring_area(rest);
    if (!(removed_here > 0.0)) {
      keep();
      continue;
    }

    ++out.cut_polygons;
    if (piece_count == 0) ++out.covered_polygons;
    out.fragment_area += removed_here;
    for (int k = 0; k < piece_count; ++k) {
      Ring piece = to_world(pieces[k], v, origin);
      const double raw_area = ring_area(piece);
      clean(piece);
      const double clean_area = ring_area(piece);
      if (piece.n < 3 || clean_area < parameters.sliver_area) {
        out.dropped_area += raw_area;
        ++out.dropped_pieces;
        continue;
      }
      out.dropped_area += raw_area - clean_area;
      Emitted tally;
      emit(piece, out.surface, tally);
      out.dropped_area += tally.area_lost + tally.invalid_area;
      out.invalid_pieces += tally.invalid;
      out.dropped_pieces += tally.invalid;
      out.parent.resize(out.surface.size(), index);
    }
    Ring removed = to_world(rest, v, origin);
    clean(removed);
    if (removed.n >= 3) {
      Emitted ignored;
      emit(removed, out.removed_region, ignored);
    }
  }
  out.removed_area = out.fragment_area + out.dropped_area;
  return out;
}

}  // namespace kerf
