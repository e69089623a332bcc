// Surfaces the fracture tests cut, and the checks every cut must pass.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "geometry/sutherland_hodgman.h"
#include "physics/fracture/surface_cut.h"

namespace kerf::testing {

inline ConvexPolygon rect(double x0, double y0, double x1, double y1) {
  const Vec2 v[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return ConvexPolygon::validated(v, "test rectangle");
}

// A row of `count` rectangles of the given width and height, tops at y = 0, from x = x0.
inline std::vector<ConvexPolygon> rectangle_row(int count, double width, double height, double x0 = 0.0) {
  std::vector<ConvexPolygon> row;
  for (int k = 0; k < count; ++k) row.push_back(rect(x0 + k * width, -height, x0 + (k + 1) * width, 0.0));
  return row;
}

inline double total_area(std::span<const ConvexPolygon> surface) {
  double a = 0.0;
  for (const ConvexPolygon& p : surface) a += signed_area(p.vertices());
  return a;
}

// The area two polygons share, computed relative to a vertex of the first (precision).
inline double shared_area(const ConvexPolygon& a, const ConvexPolygon& b) {
  const Vec2 o = a[0];
  const ConvexPolygon la = a.translated(-o), lb = b.translated(-o);
  OverlapPolygon overlap;
  VertexList<kMaxOverlapVertices> crossings;
  clip_sutherland_hodgman(la.vertices(), lb.vertices(), overlap, crossings);
  return overlap.size() < 3 ? 0.0 : signed_area(overlap.span());
}

// The largest area any two polygons of the surface share (sweep over boxes sorted in x).
inline double largest_shared_area(std::span<const ConvexPolygon> surface) {
  std::vector<std::pair<Aabb, int>> boxes;
  for (int i = 0; i < static_cast<int>(surface.size()); ++i) boxes.push_back({bounding_box(surface[i].vertices()), i});
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.first.lo.x < b.first.lo.x; });
  double worst = 0.0;
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size() && boxes[j].first.lo.x <= boxes[i].first.hi.x; ++j) {
      if (!overlaps(boxes[i].first, boxes[j].first)) continue;
      worst = std::max(worst, shared_area(surface[boxes[i].second], surface[boxes[j].second]));
    }
  }
  return worst;
}

// The area the surface lost in a cut: sum of areas before minus after, taken parent by parent
// (an untouched polygon is returned as is and contributes exactly 0), so that the rounding of
// a sum over thousands of untouched polygons does not hide the cut's own books.
inline double area_lost(std::span<const ConvexPolygon> before, const SurfaceCut& cut) {
  std::vector<double> after(before.size(), 0.0);
  for (size_t i = 0; i < cut.surface.size(); ++i) after[cut.parent[i]] += signed_area(cut.surface[i].vertices());
  double lost = 0.0;
  for (size_t j = 0; j < before.size(); ++j) lost += signed_area(before[j].vertices()) - after[j];
  return lost;
}

// What every cut must satisfy: valid polygons, parents in order, and the books balance.
inline void expect_consistent_cut(std::span<const ConvexPolygon> before, const SurfaceCut& cut) {
  ASSERT_EQ(cut.surface.size(), cut.parent.size());
  for (size_t i = 0; i < cut.surface.size(); ++i) {
    EXPECT_EQ(convex_polygon_defect(cut.surface[i].vertices()), "") << "polygon " << i;
    ASSERT_GE(cut.parent[i], 0);
    ASSERT_LT(cut.parent[i], static_cast<int>(before.size()));
    if (i > 0) {
      EXPECT_LE(cut.parent[i - 1], cut.parent[i]);
    }
  }
  for (const ConvexPolygon& p : cut.removed_region) EXPECT_EQ(convex_polygon_defect(p.vertices()), "");
  EXPECT_EQ(cut.invalid_pieces, 0);
  EXPECT_GE(cut.fragment_area, 0.0);
  EXPECT_EQ(cut.removed_area, cut.fragment_area + cut.dropped_area);
  const double lost = area_lost(before, cut);
  EXPECT_GE(lost, 0.0);
  if (cut.removed_area == 0.0) {
    EXPECT_EQ(lost, 0.0);
  } else {
    EXPECT_NEAR(lost, cut.removed_area, 1e-9 * cut.removed_area)
        << "lost " << lost << " removed " << cut.removed_area;
  }
}

}  // namespace kerf::testing
