// The overlap of two convex polygons: what the contact law needs (docs/model.md section 2).
//
// Call it with both polygons in one pair-local frame (for example centred on one body):
// overlaps are ~1e-11 m deep on grains of ~1e-5 m, and coordinates of ~1e-4 m would lose
// that to rounding before any formula here ran.
//
// Pipeline: bounding boxes -> every face of both polygons at once (face_lanes.h, on a CPU
// with AVX-512 and for up to 8 vertices), or else and within its band of rounding the
// separating axis through the centres -> clip (the smaller polygon by the larger) -> area and
// centroid of the overlap -> contact normal. The result is never NaN: a pair without a usable
// overlap comes back as kSeparate or kTouching with zero area.
//
// The clip is the one-walk clip of convex_clip.h: one table of sides, then a single walk round
// the smaller polygon (about 40 ns of the benchmark's 74 ns an overlapping pair). It hands the input
// it is not sure of (exact degeneracies, an ambiguous corner) to the Sutherland-Hodgman clip
// of sutherland_hodgman.h, which is exact for it but rebuilds the polygon once per edge of the
// larger one (65 ns for the clip alone). Both agree to ~1e-13 where both apply.
//
// What it costs a pair that is apart (BM_RejectBox, BM_RejectPair): a box reject ~2.5 ns; a
// pair whose boxes overlap ~9.5 ns with the wide face test. The scalar path alone (no AVX-512)
// settles 72 % of the benchmark's such pairs on the centre line (~8 ns a pair) and the rest in
// the clip's side table (~40 ns a pair, all told): 22 ns on average. SeparationMemory brings a
// pair that stays apart, as pairs in a run do from step to step, to one face test (7 ns), and
// a pair that stays in contact straight to the clip.
//
// The normal. The two points where the boundaries cross define the contact line (its
// tangent); the normal is perpendicular to it, oriented from a to b (towards b's centre).
// Fallback, documented: when the boundaries do not cross exactly twice (one polygon inside
// the other, or a deep overlap with four or more crossings) or the two crossings coincide,
// the normal is the minimum-penetration axis of the separating-axis test: the face normal
// along which the polygons overlap least, again oriented from a to b.
#pragma once

#include "kerf/geometry/aabb.h"
#include "kerf/geometry/polygon.h"
#include "geometry/sutherland_hodgman.h"

namespace kerf {

// A polygon placed in the pair frame, with the two things the reject tests use.
struct PlacedPolygon {
  ConvexPolygon polygon;
  Vec2 center;  // a point inside it: its centroid
  Aabb box;

  static PlacedPolygon from(const ConvexPolygon& p, Vec2 center) {
    return {p, center, bounding_box(p.vertices())};
  }
  static PlacedPolygon from(const ConvexPolygon& p) {
    return from(p, centroid(p.vertices()));
  }
};

enum class OverlapKind {
  kSeparate,     // no common point
  kTouching,     // boundaries meet, zero area (no force)
  kOverlapping,  // positive area: a contact
};

enum class OverlapStage {
  kBoundingBox,     // rejected by the boxes
  kSeparatingAxis,  // rejected by the separating axis through the centres
  kClip,            // settled by the clip
};

enum class NormalSource {
  kNone,                // no overlap, no normal
  kCrossingChord,       // perpendicular to the line through the two boundary crossings
  kMinimumPenetration,  // the documented fallback
};

struct Overlap {
  OverlapKind kind = OverlapKind::kSeparate;
  OverlapStage stage = OverlapStage::kBoundingBox;
  double area = 0.0;  // A0
  Vec2 centroid;      // c_O, where the contact forces act
  Vec2 normal;        // e_n, unit, from a to b
  Vec2 tangent;       // e_t = e_n rotated by +90 degrees
  NormalSource normal_source = NormalSource::kNone;
  int crossing_count = 0;  // distinct points where the boundaries cross
  Vec2 p1, p2;             // the crossings that define the chord, when there are two
  OverlapPolygon polygon;  // the overlap polygon, counter-clockwise

  bool overlapping() const { return kind == OverlapKind::kOverlapping; }
};

Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b);

// What a pair of bodies remembers between calls: a face that separated them last time, or that
// they were in contact. Bodies move by a tiny fraction of their size from one step to the next,
// so that face nearly always still separates, and one face test (m cross products) replaces
// the tests and the clip of a pair that is apart; and a pair in contact nearly always still is,
// and goes straight to the clip. Any value is safe: a face is believed only after it is tested,
// a contact only after the clip finds one deeper than rounding, and the answer is the same as
// without memory, to the bit.
struct SeparationMemory {
  static constexpr int kInContact = -2;
  // < 0: no face (kInContact: in contact at the last call); below a's vertex count: a's edge
  // `face`; else b's edge `face - a.size()`.
  int face = -1;

  void forget() { face = -1; }
  // Forgets a face, keeps a contact: what a caller does once the face it asked about
  // (remembered_face_separates) no longer holds.
  void forget_face() {
    if (face >= 0) face = -1;
  }
  void forget_contact() {
    if (face == kInContact) face = -1;
  }
};

// The smallest overlap area a remembered contact's clip may return by itself (1024 eps R^2, R
// the largest coordinate of either box): deeper, every reject before the clip in the cold path
// would pass the pair on too (overlap.cpp). A shallower one takes the cold path.
double contact_area_beyond_rounding(const Aabb& a, const Aabb& b);

// compute_overlap, trying what is remembered first. A pair found apart (its boxes overlapping)
// remembers the face that separates it by the widest margin, a pair that overlaps that it is in
// contact; a touch forgets, and a box reject forgets a contact but keeps a face.
Overlap compute_overlap(const PlacedPolygon& a, const PlacedPolygon& b, SeparationMemory& memory);

// The remembering call's first test on its own, for a caller that holds each polygon in its own
// frame: a and b placed by adding offset_a and offset_b to every vertex (as
// ConvexPolygon::translated does). True if a face is remembered and still separates them: the
// verdict compute_overlap reaches on the translated copies (an offset of zero can flip the sign of
// a zero, which moves no verdict). Boxes are the caller's to test first. A caller that asks this
// first makes copies only of the pairs that fail it, and forgets the face (forget_face) before it
// calls compute_overlap, which would otherwise test it again.
bool remembered_face_separates(std::span<const Vec2> a, Vec2 offset_a, std::span<const Vec2> b,
                               Vec2 offset_b, const SeparationMemory& memory);

}  // namespace kerf
