#include "geometry/overlap.h"

#include <algorithm>

#include "geometry/convex_clip.h"
#include "geometry/separating_axis.h"
#include "geometry/sutherland_hodgman.h"
#include "geometry/face_lanes.h"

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

// From the clip on: a call of its own, so that the rejects before it run in a small function
// (this one's stack frame and saved registers cost a rejected pair 1 ns).
[[gnu::noinline]] Overlap clipped_overlap(const PlacedPolygon& a, const PlacedPolygon& b) {
  Overlap out;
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

// A pair found apart before the clip.
Overlap apart_by(OverlapStage stage) {
  Overlap out;
  out.stage = stage;
  return out;
}

// The scalar path: the centre line, then the clip. A call of its own too, so that the function
// that calls the wide test keeps only the pair and the result across that call.
[[gnu::noinline]] Overlap centre_line_then_clip(const PlacedPolygon& a, const PlacedPolygon& b) {
  if (separated_along_centre_line(a.polygon.vertices(), a.center, b.polygon.vertices(), b.center)) {
    return apart_by(OverlapStage::kSeparatingAxis);
  }
  return clipped_overlap(a, b);
}

// The whole cold path, inlined into both entry points. Each way out returns a prvalue, so that
// the Overlap is built in the caller's slot.
[[gnu::always_inline]] inline Overlap cold_overlap(const PlacedPolygon& a, const PlacedPolygon& b) {
  if (!overlaps(a.box, b.box)) return apart_by(OverlapStage::kBoundingBox);
  const auto va = a.polygon.vertices();
  const auto vb = b.polygon.vertices();
  const WideFaceTest face_test = wide_face_test(static_cast<int>(va.size()), static_cast<int>(vb.size()));
  const FaceTestVerdict verdict =
      face_test != nullptr ? face_test(va.data(), vb.data(), wide_face_margin(a.box, b.box)) : FaceTestVerdict::kUnsure;
  if (verdict == FaceTestVerdict::kApart) return apart_by(OverlapStage::kSeparatingAxis);
  // A pair that crosses every face cannot be apart along the centre line either (see
  // face_lanes.h): straight to the clip.
  if (verdict == FaceTestVerdict::kCrossing) return clipped_overlap(a, b);
  return centre_line_then_clip(a, b);
}

}  // namespace

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b) { return cold_overlap(a, b); }

namespace {

// The ways the remembering call ends, each returned whole (a prvalue, or one named result),
// so that the Overlap, which carries its polygon, is built in the caller's slot and never
// copied: a copy costs more than the remembered face's test. The cold one is a call of its own,
// so that the remembered path stays a small function.

[[gnu::noinline]] Overlap compute_and_remember(const PlacedPolygon& a, const PlacedPolygon& b,
                                               SeparationMemory& memory) {
  Overlap out = cold_overlap(a, b);
  if (out.stage == OverlapStage::kBoundingBox) {
    memory.forget_contact();  // a face may separate them again when the boxes next meet
    return out;
  }
  memory.face = out.kind == OverlapKind::kSeparate ? widest_separating_face(a.polygon.vertices(), b.polygon.vertices())
                : out.overlapping()                ? SeparationMemory::kInContact
                                                   : -1;
  return out;
}

// A pair in contact at the last call, clipped straight away: what the cold path gives, as long
// as the overlap is deeper than rounding. A shallower one, or none, takes the cold path, which
// answers for it.
[[gnu::noinline]] Overlap clip_again(const PlacedPolygon& a, const PlacedPolygon& b, SeparationMemory& memory) {
  Overlap out = clipped_overlap(a, b);
  if (out.overlapping() && out.area > contact_area_beyond_rounding(a.box, b.box)) return out;
  memory.forget();
  return compute_and_remember(a, b, memory);
}

}  // namespace

// Every test before the clip in the cold path passes on an overlap of area A: it is at least
// A / (3R) deep along any direction (R bounds every coordinate), far more than the centre
// line's rounding of ~4 eps R when A is above 1024 eps R^2, four times the wide test's band.
double contact_area_beyond_rounding(const Aabb& a, const Aabb& b) { return 4.0 * wide_face_margin(a, b); }

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b, SeparationMemory& memory) {
  if (memory.face >= 0 && overlaps(a.box, b.box) &&
      remembered_face_holds<false>(a.polygon.vertices(), {}, b.polygon.vertices(), {}, memory.face)) {
    return apart_by(OverlapStage::kSeparatingAxis);
  }
  if (memory.face == SeparationMemory::kInContact && overlaps(a.box, b.box)) return clip_again(a, b, memory);
  return compute_and_remember(a, b, memory);
}

bool remembered_face_separates(std::span<const Vec2> a, Vec2 offset_a, std::span<const Vec2> b,
                               Vec2 offset_b, const SeparationMemory& memory) {
  return memory.face >= 0 && remembered_face_holds<true>(a, offset_a, b, offset_b, memory.face);
}

}  // namespace kerf
