// Polygons the geometry tests build, and an independent slow overlap reference.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/overlap.h"
#include "kerf/geometry/polygon.h"

namespace kerf::testing {

inline ConvexPolygon poly(std::initializer_list<Vec2> v) {
  return ConvexPolygon::trusted(std::vector<Vec2>(v));
}

inline ConvexPolygon square(Vec2 center, double side) {
  const Vec2 h{0.5 * side, 0.5 * side};
  return rectangle(center - h, center + h);
}

inline Overlap overlap_of(const ConvexPolygon& a, const ConvexPolygon& b) {
  return compute_overlap(PlacedPolygon::from(a), PlacedPolygon::from(b));
}

// Two answers of compute_overlap equal to the bit: everything the caller reads (the stage only
// says which test settled the pair, and a faster path may settle it sooner).
inline void expect_same_answer(const Overlap& one, const Overlap& other) {
  EXPECT_EQ(one.kind, other.kind);
  EXPECT_EQ(one.area, other.area);
  EXPECT_EQ(one.centroid, other.centroid);
  EXPECT_EQ(one.normal, other.normal);
  EXPECT_EQ(one.tangent, other.tangent);
  EXPECT_EQ(one.normal_source, other.normal_source);
  EXPECT_EQ(one.crossing_count, other.crossing_count);
  EXPECT_EQ(one.p1, other.p1);
  EXPECT_EQ(one.p2, other.p2);
  ASSERT_EQ(one.polygon.size(), other.polygon.size());
  for (int k = 0; k < one.polygon.size(); ++k) EXPECT_EQ(one.polygon[k], other.polygon[k]);
}

// Convex hull (Andrew's monotone chain), counter-clockwise, strictly convex.
inline std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// A random convex polygon of 3..max_vertices vertices around `center`, of size ~`radius`:
// the hull of random points in an ellipse, so shapes range from slivers to near-circles.
inline ConvexPolygon random_convex_polygon(std::mt19937_64& rng, Vec2 center, double radius,
                                           int max_vertices = kMaxPolygonVertices) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    const int points = 3 + static_cast<int>(u(rng) * 14);
    const double aspect = 0.2 + 0.8 * u(rng);
    const double tilt = 2.0 * std::numbers::pi * u(rng);
    std::vector<Vec2> p;
    for (int i = 0; i < points; ++i) {
      const double a = 2.0 * std::numbers::pi * u(rng);
      const double r = radius * std::sqrt(u(rng));
      const Vec2 q{r * std::cos(a), aspect * r * std::sin(a)};
      p.push_back(center + Vec2{q.x * std::cos(tilt) - q.y * std::sin(tilt),
                                q.x * std::sin(tilt) + q.y * std::cos(tilt)});
    }
    std::vector<Vec2> h = convex_hull(p);
    if (h.size() < 3 || static_cast<int>(h.size()) > max_vertices) continue;
    if (!convex_polygon_defect(h).empty()) continue;
    return ConvexPolygon::trusted(h);
  }
}

// Pairs the kernel meets, drawn from `rng`.
struct PolygonPair {
  ConvexPolygon a, b;
};

// Two polygons of size ~1 with centres up to 1.2 apart in x and y: overlapping or not.
inline PolygonPair random_nearby_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ConvexPolygon a = random_convex_polygon(rng, {0, 0}, 1.0);
  const Vec2 at{1.2 * u(rng), 1.2 * u(rng)};
  return {a, random_convex_polygon(rng, at, 1.0)};
}

// A 1 um grain (b) within 1 um of the middle of an edge of a 500 um body (a), in the grain's
// frame, as the engine places every pair (small coordinates keep the small polygon's digits).
inline PolygonPair small_grain_at_large_edge(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ConvexPolygon big = random_convex_polygon(rng, {0, 0}, 250e-6);
  const Vec2 grain_center = 0.5 * (big[0] + big[1]) + Vec2{1e-6 * u(rng), 1e-6 * u(rng)};
  return {big.translated(-grain_center), random_convex_polygon(rng, {0, 0}, 1e-6)};
}

// Two polygons of size ~1 with their extreme vertices along a random direction pressed into
// each other by `depth`: two corners in contact.
inline PolygonPair corners_pressed(std::mt19937_64& rng, double depth) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const ConvexPolygon a = random_convex_polygon(rng, {0, 0}, 1.0);
  const ConvexPolygon b0 = random_convex_polygon(rng, {0, 0}, 1.0);
  const double angle = 2 * std::numbers::pi * u(rng);
  const Vec2 dir{std::cos(angle), std::sin(angle)};
  Vec2 tip_a = a[0], tip_b = b0[0];
  for (Vec2 p : a) if (dot(p, dir) > dot(tip_a, dir)) tip_a = p;
  for (Vec2 p : b0) if (dot(p, dir) < dot(tip_b, dir)) tip_b = p;
  return {a, b0.translated(tip_a - tip_b - depth * dir)};
}

// The slow reference, independent of the engine's clipping: the overlap of two convex
// polygons is the convex hull of the vertices of each inside the other and of the points
// where their edges cross.
struct ReferenceOverlap {
  double area = 0.0;
  Vec2 centroid;
};

inline bool inside_or_on(Vec2 p, const ConvexPolygon& q) {
  for (int i = 0; i < q.size(); ++i) {
    if (cross(q[(i + 1) % q.size()] - q[i], p - q[i]) < 0) return false;
  }
  return true;
}

inline ReferenceOverlap reference_overlap(const ConvexPolygon& a, const ConvexPolygon& b) {
  std::vector<Vec2> pts;
  for (Vec2 p : a) if (inside_or_on(p, b)) pts.push_back(p);
  for (Vec2 p : b) if (inside_or_on(p, a)) pts.push_back(p);
  for (int i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], r = a[(i + 1) % a.size()] - a[i];
    for (int j = 0; j < b.size(); ++j) {
      const Vec2 q = b[j], s = b[(j + 1) % b.size()] - b[j];
      const double d = cross(r, s);
      if (d == 0) continue;
      const double t = cross(q - p, s) / d, w = cross(q - p, r) / d;
      if (t >= 0 && t <= 1 && w >= 0 && w <= 1) pts.push_back(p + t * r);
    }
  }
  ReferenceOverlap out;
  const std::vector<Vec2> h = convex_hull(pts);
  if (h.size() < 3) return out;
  // Area and centroid by triangle fan from the first hull point.
  Vec2 m;
  for (size_t i = 1; i + 1 < h.size(); ++i) {
    const double t = 0.5 * cross(h[i] - h[0], h[i + 1] - h[0]);
    out.area += t;
    m += (t / 3.0) * (h[0] + h[i] + h[i + 1]);
  }
  if (out.area > 0) out.centroid = (1.0 / out.area) * m;
  return out;
}

}  // namespace kerf::testing
