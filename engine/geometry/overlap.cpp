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

}  // namespace

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b) {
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
  if (clip_convex(small.polygon.vertices(), small.center, large.polygon.vertices(), large.center,
                  out.polygon, crossings) == ClipOutcome::kUnsure) {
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

}  // namespace kerf
