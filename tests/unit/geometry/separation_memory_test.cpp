// SeparationMemory: the remembered face changes how fast an answer comes, never the answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/separating_axis.h"
#include "polygon_fixtures.h"

namespace kerf {
namespace {

// The margin by which edge `f` of p keeps q out (> 0), or <= 0 if it does not.
double face_margin(const ConvexPolygon& p, int f, const ConvexPolygon& q) {
  const Vec2 c = p[f], e = p[(f + 1) % p.size()] - c;
  double nearest = -INFINITY;
  for (Vec2 v : q) nearest = std::max(nearest, cross(e, v - c));
  return -nearest / norm(e);
}

double remembered_margin(const ConvexPolygon& a, const ConvexPolygon& b, int face) {
  return face < a.size() ? face_margin(a, face, b) : face_margin(b, face - a.size(), a);
}

TEST(SeparationMemory, SameAnswerWithFreshWarmOrStaleMemory) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Includes faces no polygon has, and a contact that is not one.
  std::uniform_int_distribution<int> any_face(SeparationMemory::kInContact, 40);
  int apart_with_boxes = 0, remembered_hits = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon b = testing::random_convex_polygon(rng, {1.6 * u(rng), 1.6 * u(rng)}, 1.0);
    const PlacedPolygon pa = PlacedPolygon::from(a), pb = PlacedPolygon::from(b);
    const Overlap plain = compute_overlap(pa, pb);

    SeparationMemory fresh;
    testing::expect_same_answer(compute_overlap(pa, pb, fresh), plain);
    SeparationMemory warm = fresh;  // what the first call left
    const Overlap again = compute_overlap(pa, pb, warm);
    testing::expect_same_answer(again, plain);
    SeparationMemory stale{any_face(rng)};
    testing::expect_same_answer(compute_overlap(pa, pb, stale), plain);

    if (plain.stage != OverlapStage::kBoundingBox && plain.kind == OverlapKind::kSeparate) {
      ++apart_with_boxes;
      // Apart: a face is remembered, it separates, and none separates by more.
      ASSERT_GE(fresh.face, 0) << "trial " << trial;
      const double margin = remembered_margin(a, b, fresh.face);
      EXPECT_GT(margin, 0.0);
      for (int f = 0; f < a.size() + b.size(); ++f) {
        EXPECT_LE(remembered_margin(a, b, f), margin * (1 + 1e-12)) << "face " << f;
      }
      remembered_hits += again.stage == OverlapStage::kSeparatingAxis;
    } else if (plain.stage != OverlapStage::kBoundingBox) {
      // Overlapping: a contact, which the next call clips straight away; touching: nothing.
      EXPECT_EQ(fresh.face, plain.overlapping() ? SeparationMemory::kInContact : -1);
      EXPECT_EQ(warm.face, fresh.face);
    }
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(apart_with_boxes, 500);
  EXPECT_EQ(remembered_hits, apart_with_boxes);  // the same pair again: the face still holds
}

TEST(SeparationMemory, AFaceThatNoLongerSeparatesIsForgotten) {
  // A hexagon off the square's corner, boxes overlapping: apart, kept out only by its own face
  // between the vertices at 180 and 240 degrees (margin 0.09). Then moved in: that face no
  // longer separates, the clip runs, and nothing is kept.
  const ConvexPolygon square = testing::square({0, 0}, 2);
  SeparationMemory memory;
  const Overlap apart = compute_overlap(PlacedPolygon::from(square), PlacedPolygon::from(regular_polygon(6, 1.0, {1.7, 1.7})), memory);
  ASSERT_EQ(apart.kind, OverlapKind::kSeparate);
  ASSERT_EQ(apart.stage, OverlapStage::kSeparatingAxis);
  EXPECT_EQ(memory.face, 4 + 3);
  EXPECT_NEAR(remembered_margin(square, regular_polygon(6, 1.0, {1.7, 1.7}), memory.face),
              0.7 * std::sqrt(3.0) / 2 + 0.35 - std::sqrt(3.0) / 2, 1e-12);
  const Overlap pressed = compute_overlap(PlacedPolygon::from(square), PlacedPolygon::from(regular_polygon(6, 1.0, {1.4, 1.4})), memory);
  EXPECT_TRUE(pressed.overlapping());
  EXPECT_EQ(memory.face, SeparationMemory::kInContact);
  // Let go again: the remembered contact is clipped, found to be none, and the cold path gives
  // the answer, with the face to remember.
  const Overlap released = compute_overlap(PlacedPolygon::from(square), PlacedPolygon::from(regular_polygon(6, 1.0, {1.7, 1.7})), memory);
  EXPECT_EQ(released.kind, OverlapKind::kSeparate);
  EXPECT_EQ(released.stage, OverlapStage::kSeparatingAxis);
  EXPECT_EQ(memory.face, 4 + 3);
}

// A remembered contact goes straight to the clip only when the overlap it finds is deeper than
// rounding could hide from the tests before the clip; a shallower one, down to an overlap of a
// few ulps, takes the cold path, so that the answer is the cold one in both.
TEST(SeparationMemory, ARememberedContactAgreesWithTheColdPathDownToAnUlpDeep) {
  const ConvexPolygon square = testing::square({0, 0}, 2);  // edges at +-1
  int shallow = 0, deep = 0;  // overlaps below and above the band the remembered clip trusts
  for (const double depth : {1e-1, 1e-6, 1e-12, 1e-14, 1e-15, 4e-16, 2e-16, 0.0, -2e-16, -1e-12}) {
    // A triangle pressing its apex into the square's right edge by `depth`.
    const ConvexPolygon apex = ConvexPolygon::trusted(std::vector<Vec2>{{1.0 - depth, 0.0}, {2.0, -0.5}, {2.0, 0.5}});
    const PlacedPolygon pa = PlacedPolygon::from(square), pb = PlacedPolygon::from(apex);
    const Overlap plain = compute_overlap(pa, pb);
    SeparationMemory contact{SeparationMemory::kInContact};
    const Overlap remembered = compute_overlap(pa, pb, contact);
    testing::expect_same_answer(remembered, plain);
    if (plain.overlapping()) {
      EXPECT_EQ(contact.face, SeparationMemory::kInContact);
    } else if (plain.stage == OverlapStage::kBoundingBox) {
      EXPECT_EQ(contact.face, -1);  // let go so far that the boxes are apart: no contact, no face
    } else if (plain.kind == OverlapKind::kSeparate) {
      EXPECT_GE(contact.face, 0);  // the face that keeps them apart
    } else {
      EXPECT_EQ(contact.face, -1);  // a touch
    }
    const double band = contact_area_beyond_rounding(pa.box, pb.box);
    shallow += plain.overlapping() && plain.area <= band;
    deep += plain.overlapping() && plain.area > band;
    if (HasFailure()) FAIL() << "depth " << depth;
  }
  EXPECT_GE(shallow, 2);  // both ways of the remembered contact were taken
  EXPECT_GE(deep, 1);
}

// The world holds each shape in its own frame and asks remembered_face_separates with the offsets
// into the pair's frame (one of them zero), so as to make no copies. Its verdict must be the one
// that compute_overlap reaches on the translated copies, to the bit: checked at random offsets,
// and on the edge of the verdict, with b moved in by its margin and an ulp-scale nudge either way.
TEST(SeparationMemory, TheVerdictOnShapesInTheirOwnFramesIsTheOneOnTranslatedCopies) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> nudge(-4, 4);
  int held = 0, failed = 0;
  // The reference: the remembered face tested on translated copies, which is what
  // compute_overlap(copy_a, copy_b, memory) tries first.
  const auto check = [&](const ConvexPolygon& a, Vec2 offset_a, const ConvexPolygon& b, Vec2 offset_b,
                         const SeparationMemory& memory) {
    const ConvexPolygon copy_a = a.translated(offset_a), copy_b = b.translated(offset_b);
    const int n = a.size();
    const bool on_copies = memory.face < n
                               ? face_separates(copy_a.vertices(), memory.face, copy_b.vertices())
                               : face_separates(copy_b.vertices(), memory.face - n, copy_a.vertices());
    const bool in_frames = remembered_face_separates(a.vertices(), offset_a, b.vertices(), offset_b, memory);
    EXPECT_EQ(in_frames, on_copies);
    (in_frames ? held : failed) += 1;
  };
  for (int trial = 0; trial < 4000; ++trial) {
    const ConvexPolygon a = testing::random_convex_polygon(rng, {0, 0}, 1.0);
    const ConvexPolygon b = testing::random_convex_polygon(rng, {1.6 * u(rng), 1.6 * u(rng)}, 1.0);
    SeparationMemory memory;
    compute_overlap(PlacedPolygon::from(a), PlacedPolygon::from(b), memory);
    if (memory.face < 0) continue;
    // As the world calls it: the frame on one of the two, the other moved by a large offset.
    const Vec2 far{1e3 * u(rng), 1e3 * u(rng)};
    const bool a_in_frame = trial % 2 == 0;
    const Vec2 offset_a = a_in_frame ? Vec2{} : far, offset_b = a_in_frame ? far : Vec2{};
    check(a.translated(-offset_a), offset_a, b.translated(-offset_b), offset_b, memory);
    // On the edge of the verdict: b moved in along the face's normal by its margin, then nudged.
    const int n = a.size();
    const bool of_a = memory.face < n;
    const ConvexPolygon& p = of_a ? a : b;
    const int f = of_a ? memory.face : memory.face - n;
    const Vec2 e = p[(f + 1) % p.size()] - p[f];
    const Vec2 inward = (1.0 / norm(e)) * perp(e);  // into p
    const double margin = remembered_margin(a, b, memory.face);
    const Vec2 move = (margin * (1 + 1e-15 * nudge(rng))) * (of_a ? inward : -inward);
    const ConvexPolygon b_edge = b.translated(move);
    check(a.translated(-offset_a), offset_a, b_edge.translated(-offset_b), offset_b, memory);
    if (HasFailure()) FAIL() << "trial " << trial;
  }
  EXPECT_GT(held, 500);
  EXPECT_GT(failed, 100);  // the edge cases go both ways
  // No face remembered, or one no polygon has: never separates.
  const ConvexPolygon a = testing::square({0, 0}, 1), b = testing::square({3, 0}, 1);
  EXPECT_FALSE(remembered_face_separates(a.vertices(), {}, b.vertices(), {}, SeparationMemory{}));
  EXPECT_FALSE(remembered_face_separates(a.vertices(), {}, b.vertices(), {}, SeparationMemory{8}));
  EXPECT_TRUE(remembered_face_separates(a.vertices(), {}, b.vertices(), {}, SeparationMemory{1}));
  EXPECT_FALSE(remembered_face_separates(a.vertices(), {5, 0}, b.vertices(), {}, SeparationMemory{1}));
}

}  // namespace
}  // namespace kerf
