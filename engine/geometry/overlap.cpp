#include "geometry/overlap.h"

#include <algorithm>

#include "geometry/convex_clip.h"
#include "geometry/separating_axis.h"
#include "geometry/sutherland_hodgman.h"

namespace kerf {

namespace {

// A chord shorter than this (relative to the pair's extent) gives no trustworthy direction.
constexpr double kShortestChordRelative = 1e-11;

double pair_extent(const Aabb& a, const Aabb& b) {
  const double w = std::max(a.hi.x, b.hi.x) - std::min(a.lo.x, b.lo.x);
  const double h = std::max(a.hi.y, b.hi.y) - std::min(a.lo.y, b.lo.y);
  return std::max(w, h);
}

// Chooses the contact normal from the crossings, or from the fallback axis.
void set_normal(const PlacedPolygon& a, const PlacedPolygon& b,
                const VertexList<kMaxOverlapVertices>& crossings, double extent, Overlap& out) {
  out.crossing_count = crossings.size();
  if (crossings.size() == 2) {
    const Vec2 chord = crossings[1] - crossings[0];
    const double length = norm(chord);
    if (length > kShortestChordRelative * extent) {
      Vec2 n = (1.0 / length) * perp(chord);
      if (dot(n, b.center - a.center) < 0.0) n = -n;
      out.normal = n;
      out.p1 = crossings[0];
      out.p2 = crossings[1];
      out.normal_source = NormalSource::kCrossingChord;
      out.tangent = perp(out.normal);
      return;
    }
  }
  out.normal = minimum_penetration_axis(a.polygon.vertices(), b.polygon.vertices(), nullptr);
  out.normal_source = NormalSource::kMinimumPenetration;
  out.tangent = perp(out.normal);
}

// The remembered face's test, on polygons already placed (kMoved false) or to be moved by their
// offsets (kMoved true).
template <bool kMoved>
[[gnu::always_inline]] inline bool remembered_face_holds(std::span<const Vec2> a, Vec2 offset_a,
                                                        std::span<const Vec2> b, Vec2 offset_b, int face) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (face < n) return detail::face_separates<kMoved>(a, offset_a, face, b, offset_b);
  if (face < n + m) return detail::face_separates<kMoved>(b, offset_b, face - n, a, offset_a);
  return false;  // remembered from before a body changed shape
}

// The face (numbered as in SeparationMemory) that separates a from b by the widest margin,
// the one that will go on separating them the longest, or -1 if none does strictly.
int widest_separating_face(std::span<const Vec2> a, std::span<const Vec2> b) {
  const LeastOverlapFace least = least_overlap_face(a, b);
  return least.depth < 0.0 ? least.face : -1;
}

// The whole cold path, inlined into both entry points (a call layer more cost the remembering
// one 1 ns an overlapping pair).
[[gnu::always_inline]] inline Overlap cold_overlap(const PlacedPolygon& a, const PlacedPolygon& b) {
  Overlap out;
  if (!overlaps(a.box, b.box)) return out;
  const auto va = a.polygon.vertices();
  const auto vb = b.polygon.vertices();
  out.stage = OverlapStage::kSeparatingAxis;
  if (separated_along_centre_line(va, a.center, vb, b.center)) return out;

  const double extent = pair_extent(a.box, b.box);
  out.stage = OverlapStage::kClip;
  // Clip the smaller polygon by the larger: new vertices are interpolated along the clipped
  // polygon's edges, so they carry the precision of the smaller one's size.
  VertexList<kMaxOverlapVertices> crossings;
  const bool a_smaller = std::max(a.box.width(), a.box.height()) <=
                         std::max(b.box.width(), b.box.height());
  const PlacedPolygon& small = a_smaller ? a : b;
  const PlacedPolygon& large = a_smaller ? b : a;
  if (clip_convex(small.polygon.vertices(), large.polygon.vertices(), large.center, out.polygon,
                  crossings) == ClipOutcome::kUnsure) {
    clip_sutherland_hodgman(small.polygon.vertices(), large.polygon.vertices(), out.polygon, crossings);
  }

  const AreaCentroid ac =
      out.polygon.size() >= 3 ? area_and_centroid(out.polygon.span()) : AreaCentroid{};
  if (!(ac.area > 0.0)) {
    // Boundaries that meet without enclosing area: a touch, not a contact.
    out.kind = crossings.empty() ? OverlapKind::kSeparate : OverlapKind::kTouching;
    out.polygon.clear();
    return out;
  }
  out.kind = OverlapKind::kOverlapping;
  out.area = ac.area;
  out.centroid = ac.centroid;
  set_normal(a, b, crossings, extent, out);
  return out;
}

}  // namespace

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b) { return cold_overlap(a, b); }

namespace {

// The two ways the remembering call ends, each returned whole (a prvalue, or one named result),
// so that the Overlap, which carries its polygon, is built in the caller's slot and never
// copied: a copy costs more than the remembered face's test. The cold one is a call of its own,
// so that the remembered path stays a small function.
Overlap apart_along_a_face() {
  Overlap out;
  out.stage = OverlapStage::kSeparatingAxis;
  return out;
}

[[gnu::noinline]] Overlap compute_and_remember(const PlacedPolygon& a, const PlacedPolygon& b,
                                               SeparationMemory& memory) {
  Overlap out = cold_overlap(a, b);
  if (out.stage == OverlapStage::kBoundingBox) return out;
  memory.face = out.kind == OverlapKind::kSeparate
                    ? widest_separating_face(a.polygon.vertices(), b.polygon.vertices())
                    : -1;
  return out;
}

}  // namespace

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b, SeparationMemory& memory) {
  if (memory.face >= 0 && overlaps(a.box, b.box) &&
      remembered_face_holds<false>(a.polygon.vertices(), {}, b.polygon.vertices(), {}, memory.face)) {
    return apart_along_a_face();
  }
  return compute_and_remember(a, b, memory);
}

bool remembered_face_separates(std::span<const Vec2> a, Vec2 offset_a, std::span<const Vec2> b,
                               Vec2 offset_b, const SeparationMemory& memory) {
  return memory.face >= 0 && remembered_face_holds<true>(a, offset_a, b, offset_b, memory.face);
}

}  // namespace kerf
