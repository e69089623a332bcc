// Cutting a fragment out of the surface: the cases of docs/model.md section 4, each against the
// area the geometry gives in closed form.
#include "physics/fracture/surface_cut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "surface_fixtures.h"

namespace kerf {
namespace {

using testing::expect_consistent_cut;
using testing::rect;
using testing::rectangle_row;

constexpr double um = 1e-6;
constexpr double kForce = 0.05;  // N: the worked example

double lc() { return lateral_crack_length(kForce); }
double hc() { return lateral_crack_depth(kForce); }

// A row of 20 rectangles 25 um x 100 um, the window [0, 500 um], top at y = 0.
std::vector<ConvexPolygon> row() { return rectangle_row(20, 25 * um, 100 * um); }

int pieces_of(const SurfaceCut& cut, int parent) {
  int n = 0;
  for (int p : cut.parent) n += p == parent;
  return n;
}

TEST(SurfaceCut, NotchInsideOnePolygon) {
  const std::vector<ConvexPolygon> s = row();
  // Contact point in the middle of polygon 8, just under the surface (the overlap zone).
  const Fragment f = indentation_fragment({212.5 * um, -0.05 * um}, {0, 1}, kForce);
  const SurfaceCut cut = cut_surface(s, f);
  expect_consistent_cut(s, cut);
  // Removed: the rectangle 2 lc wide from depth hc below the contact point to the surface.
  const double expected = 2 * lc() * (hc() + 0.05 * um);
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  EXPECT_EQ(cut.dropped_area, 0.0);
  EXPECT_EQ(cut.cut_polygons, 1);
  EXPECT_EQ(pieces_of(cut, 8), 3);  // the bulk below the crack and two shoulders
  EXPECT_EQ(cut.surface.size(), s.size() + 2);
  ASSERT_EQ(cut.removed_region.size(), 1u);
  EXPECT_NEAR(signed_area(cut.removed_region[0].vertices()), expected, 1e-12 * expected);
  // The polygons it did not touch are returned bit for bit.
  for (size_t i = 0; i < cut.surface.size(); ++i) {
    if (cut.parent[i] == 8) continue;
    const ConvexPolygon& original = s[cut.parent[i]];
    ASSERT_EQ(cut.surface[i].size(), original.size());
    for (int k = 0; k < original.size(); ++k) EXPECT_EQ(cut.surface[i][k], original[k]);
  }
}

TEST(SurfaceCut, CavityEntirelyInsideOnePolygon) {
  // A fragment that does not reach the surface: a hole, leaving a ring of four pieces.
  const std::vector<ConvexPolygon> s = row();
  const Fragment f = indentation_fragment({112.5 * um, -30 * um}, {0, 1}, kForce);
  const SurfaceCut cut = cut_surface(s, f);
  expect_consistent_cut(s, cut);
  const double expected = 2 * lc() * 2 * hc();  // depth hc below, clearance hc above
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  EXPECT_EQ(pieces_of(cut, 4), 4);
  EXPECT_LT(testing::largest_shared_area(cut.surface), 1e-30);
}

TEST(SurfaceCut, StraddlingTwoPolygons) {
  const std::vector<ConvexPolygon> s = row();
  // Centred 0.3 um right of the edge x = 250 um between polygons 9 and 10.
  const double x = 250.3 * um;
  const Fragment f = indentation_fragment({x, 0.0}, {0, 1}, kForce);
  const SurfaceCut cut = cut_surface(s, f);
  expect_consistent_cut(s, cut);
  const double expected = 2 * lc() * hc();
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  EXPECT_EQ(cut.cut_polygons, 2);
  EXPECT_EQ(pieces_of(cut, 9), 2);  // bulk and the left shoulder
  EXPECT_EQ(pieces_of(cut, 10), 2);  // bulk and the right shoulder
  ASSERT_EQ(cut.removed_region.size(), 2u);
  // Each side loses its share: (250 - (x - lc)) hc on the left.
  const double left = (250 * um - (x - lc())) * hc();
  EXPECT_NEAR(signed_area(cut.removed_region[0].vertices()), left, 1e-9 * left);
  EXPECT_LT(testing::largest_shared_area(cut.surface), 1e-30);
}

TEST(SurfaceCut, NeighboursGetBitIdenticalCrossingPoints) {
  // The crack line crosses the shared edge x = 250 um once for polygon 9 (walking it up) and
  // once for polygon 10 (walking it down): the same point, to the bit, so no gap or overlap.
  const std::vector<ConvexPolygon> s = row();
  const SurfaceCut cut = cut_surface(s, indentation_fragment({250.3 * um, 0.0}, {0.05, 1}, kForce));
  expect_consistent_cut(s, cut);
  std::vector<Vec2> on_edge[2];
  for (size_t i = 0; i < cut.surface.size(); ++i) {
    if (cut.parent[i] != 9 && cut.parent[i] != 10) continue;
    for (Vec2 p : cut.surface[i]) {
      if (p.x == 250 * um && p.y < 0.0 && p.y > -100 * um) on_edge[cut.parent[i] - 9].push_back(p);
    }
  }
  ASSERT_FALSE(on_edge[0].empty());
  for (Vec2 p : on_edge[0]) {
    EXPECT_NE(std::find(on_edge[1].begin(), on_edge[1].end(), p), on_edge[1].end()) << p.y;
  }
}

TEST(SurfaceCut, VertexOnACuttingLineIsSnapped) {
  // The fragment's left side meets the edge x = 250 um to within rounding of the contact
  // point's coordinate (~1e-20 m): polygon 9 is touched, not cut into a 1e-20 m sliver.
  const std::vector<ConvexPolygon> s = row();
  const SurfaceCut cut = cut_surface(s, indentation_fragment({250 * um + lc(), 0.0}, {0, 1}, kForce));
  expect_consistent_cut(s, cut);
  EXPECT_EQ(cut.cut_polygons, 1);
  EXPECT_EQ(pieces_of(cut, 9), 1);
  EXPECT_EQ(cut.dropped_pieces, 0);
  const double expected = 2 * lc() * hc();
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
}

TEST(SurfaceCut, CoveringAWholePolygon) {
  // A small asperity on top of polygon 3, inside the fragment's clearance: removed whole.
  std::vector<ConvexPolygon> s = row();
  const double x = 87.5 * um;
  s.insert(s.begin() + 4, rect(x - 0.2 * um, 0.0, x + 0.2 * um, 0.4 * um));
  const Fragment f = indentation_fragment({x, 0.0}, {0, 1}, kForce);
  const SurfaceCut cut = cut_surface(s, f);
  expect_consistent_cut(s, cut);
  const double expected = 2 * lc() * hc() + 0.4 * um * 0.4 * um;
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  EXPECT_EQ(cut.cut_polygons, 2);
  EXPECT_EQ(cut.covered_polygons, 1);
  EXPECT_EQ(pieces_of(cut, 4), 0);
  EXPECT_EQ(cut.surface.size(), s.size() - 1 + 2);
}

TEST(SurfaceCut, AtTheWindowEdge) {
  // The row ends at x = 0; a fragment half beyond it removes only the part on the surface.
  const std::vector<ConvexPolygon> s = row();
  const double x = 0.3 * um;
  const SurfaceCut cut = cut_surface(s, indentation_fragment({x, 0.0}, {0, 1}, kForce));
  expect_consistent_cut(s, cut);
  const double expected = (x + lc()) * hc();
  EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  EXPECT_EQ(pieces_of(cut, 0), 2);  // the bulk and the right shoulder
  // And at the far end, x = 500 um.
  const double x_end = 500 * um - 0.7 * um;
  const SurfaceCut end = cut_surface(s, indentation_fragment({x_end, 0.0}, {0, 1}, kForce));
  expect_consistent_cut(s, end);
  const double expected_end = (0.7 * um + lc()) * hc();
  EXPECT_NEAR(end.removed_area, expected_end, 1e-12 * expected_end);
}

TEST(SurfaceCut, TiltedFragmentRemovesTwoLcTimesHc) {
  // Rotated by theta about the contact point on a flat top: the part below y = 0 is
  // the integral over u in [-lc, lc] of (hc - u tan theta), = 2 lc hc, while lc tan theta
  // stays below both hc and the clearance.
  const std::vector<ConvexPolygon> s = row();
  for (double theta : {0.2, -0.35, 0.6}) {
    SCOPED_TRACE(theta);
    ASSERT_LT(lc() * std::tan(std::abs(theta)), hc());
    const Fragment f =
        indentation_fragment({137.1 * um, 0.0}, {-std::sin(theta), std::cos(theta)}, kForce);
    const SurfaceCut cut = cut_surface(s, f);
    expect_consistent_cut(s, cut);
    const double expected = 2 * lc() * hc();
    EXPECT_NEAR(cut.removed_area, expected, 1e-12 * expected);
  }
}

TEST(SurfaceCut, FarAwayOrOnlyTouchingLeavesTheSurfaceAlone) {
  const std::vector<ConvexPolygon> s = row();
  auto expect_untouched = [&](const Fragment& f) {
    const SurfaceCut cut = cut_surface(s, f);
    EXPECT_EQ(cut.removed_area, 0.0);
    EXPECT_EQ(cut.cut_polygons, 0);
    EXPECT_TRUE(cut.removed_region.empty());
    ASSERT_EQ(cut.surface.size(), s.size());
    for (size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(cut.parent[i], static_cast<int>(i));
      for (int k = 0; k < s[i].size(); ++k) EXPECT_EQ(cut.surface[i][k], s[i][k]);
    }
  };
  expect_untouched(indentation_fragment({100 * um, 20 * um}, {0, 1}, kForce));
  // The fragment's bottom edge lies exactly on the surface: they touch, sharing no area.
  expect_untouched(rectangular_fragment({100 * um, 2 * um}, {0, 1}, 1 * um, 2 * um, 1 * um));
  // Its side on the window's left end.
  expect_untouched(rectangular_fragment({-1 * um, -10 * um}, {0, 1}, 1 * um, 2 * um, 1 * um));
}

TEST(SurfaceCut, SliverIsDroppedAndCountedAsRemoved) {
  // The fragment's right side 1e-11 m short of the edge x = 25 um: the right shoulder of
  // polygon 0 would be 1e-11 m x hc = 2.5e-17 m^2, below the 1e-16 m^2 threshold.
  const std::vector<ConvexPolygon> s = row();
  const double gap = 1e-11;
  const double x = 25 * um - gap - lc();
  const SurfaceCut cut = cut_surface(s, indentation_fragment({x, 0.0}, {0, 1}, kForce));
  expect_consistent_cut(s, cut);
  EXPECT_EQ(cut.dropped_pieces, 1);
  EXPECT_NEAR(cut.dropped_area, gap * hc(), 1e-4 * gap * hc());  // gap is known to ~1e-21 m
  EXPECT_EQ(pieces_of(cut, 0), 2);  // the bulk and the left shoulder
  const double expected = (2 * lc() + gap) * hc();
  EXPECT_NEAR(cut.removed_area, expected, 1e-9 * expected);
  // With no threshold the sliver stays, a valid (thin) polygon.
  const SurfaceCut kept = cut_surface(s, indentation_fragment({x, 0.0}, {0, 1}, kForce), {0.0});
  expect_consistent_cut(s, kept);
  EXPECT_EQ(kept.dropped_pieces, 0);
  EXPECT_EQ(pieces_of(kept, 0), 3);
}

TEST(SurfaceCut, SixteenGonPieceIsSplitToSixteenVertices) {
  // A regular 16-gon of radius R with a vertex at the top; the crack line at depth hc cuts off
  // only that vertex (hc < R (1 - cos 22.5 deg)), so the piece below it has 15 + 2 = 17
  // vertices and must be split. The removed part is the roof of the two top edges
  // (slope tan 11.25 deg) over |u| <= lc: 2 lc hc - tan(11.25 deg) lc^2.
  const double radius = 50 * um;
  ASSERT_LT(hc(), radius * (1 - std::cos(std::numbers::pi / 8)));
  const Vec2 center{300 * um, -radius};
  std::vector<Vec2> v;
  for (int k = 0; k < 16; ++k) {
    const double a = std::numbers::pi / 2 + 2 * std::numbers::pi * k / 16;
    v.push_back(center + Vec2{radius * std::cos(a), radius * std::sin(a)});
  }
  const std::vector<ConvexPolygon> s = {ConvexPolygon::validated(v, "16-gon")};
  const SurfaceCut cut = cut_surface(s, indentation_fragment(v[0], {0, 1}, kForce));
  expect_consistent_cut(s, cut);
  for (const ConvexPolygon& p : cut.surface) EXPECT_LE(p.size(), kMaxPolygonVertices);
  EXPECT_EQ(cut.surface.size(), 4u);  // the 17-gon as two, and two shoulders
  const double expected = 2 * lc() * hc() - std::tan(std::numbers::pi / 16) * lc() * lc();
  EXPECT_NEAR(cut.removed_area, expected, 1e-9 * expected);
}

TEST(SurfaceCut, LocalFrameKeepsMicrometreCutsPreciseFarFromTheOrigin) {
  // The same cut near x = 0 and near x = 490 um (and 5 mm) removes the same area: the
  // arithmetic happens relative to the contact point.
  const SurfaceCut near = cut_surface(rectangle_row(2, 25 * um, 100 * um, 0.0),
                                      indentation_fragment({10.1 * um, 0.0}, {0.1, 1}, kForce));
  for (double x0 : {490 * um, 5e-3}) {
    SCOPED_TRACE(x0);
    const std::vector<ConvexPolygon> s = rectangle_row(2, 25 * um, 100 * um, x0);
    const SurfaceCut far = cut_surface(s, indentation_fragment({x0 + 10.1 * um, 0.0}, {0.1, 1}, kForce));
    expect_consistent_cut(s, far);
    EXPECT_NEAR(far.removed_area, near.removed_area, 1e-9 * near.removed_area);
  }
}

TEST(SurfaceCut, BadInputIsRefused) {
  const std::vector<ConvexPolygon> s = row();
  const Fragment good = indentation_fragment({100 * um, 0.0}, {0, 1}, kForce);
  auto message = [&](std::span<const ConvexPolygon> surface, const Fragment& f, SurfaceCutParameters p) {
    try {
      cut_surface(surface, f, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(s, good, {}), "");
  EXPECT_NE(message(s, good, {-1.0}).find("sliver_area = -1 m^2 is out of range; allowed [0, inf) m^2"),
            std::string::npos);
  EXPECT_NE(message(s, good, {NAN}).find("sliver_area = nan"), std::string::npos);

  Fragment not_finite = good;
  not_finite.origin.x = NAN;
  EXPECT_NE(message(s, not_finite, {}).find("fragment origin"), std::string::npos);
  // Clockwise fragment (trusted lets it through; cut_surface must not).
  const Vec2 cw[4] = {{0, 0}, {0, 1e-6}, {1e-6, 1e-6}, {1e-6, 0}};
  const Fragment clockwise{{100 * um, 0.0}, ConvexPolygon::trusted(cw)};
  EXPECT_NE(message(s, clockwise, {}).find("cut_surface: fragment: vertices are clockwise"), std::string::npos);
  EXPECT_NE(message(s, Fragment{{0, 0}, ConvexPolygon()}, {}).find("cut_surface: fragment: has 0 vertices"),
            std::string::npos);

  // A bad surface polygon under the fragment is named by its index.
  std::vector<ConvexPolygon> bad = s;
  const Vec2 cw_square[4] = {{75 * um, -100 * um}, {75 * um, 0}, {100 * um, 0}, {100 * um, -100 * um}};
  bad[3] = ConvexPolygon::trusted(cw_square);
  EXPECT_NE(message(bad, good, {}).find("cut_surface: surface polygon 3: vertices are clockwise"),
            std::string::npos);
  // An empty polygon anywhere.
  bad = s;
  bad[17] = ConvexPolygon();
  EXPECT_NE(message(bad, good, {}).find("cut_surface: surface polygon 17: has 0 vertices"), std::string::npos);
}

}  // namespace
}  // namespace kerf
