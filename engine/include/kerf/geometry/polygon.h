// Convex polygons with 3 to 16 vertices in counter-clockwise order, and their properties.
//
// A ConvexPolygon is a small fixed-capacity value type (no heap), so that pair routines can
// build polygons in a pair-local frame on the stack. Polygons from outside the engine (scene
// files, clients) enter only through ConvexPolygon::validated(), which rejects anything that
// is not a proper convex counter-clockwise polygon with a message naming the problem.
#pragma once

#include <array>
#include <cassert>
#include <span>
#include <string>
#include <string_view>

#include "kerf/geometry/aabb.h"
#include "kerf/geometry/transform.h"
#include "kerf/geometry/vec2.h"

namespace kerf {

inline constexpr int kMinPolygonVertices = 3;
inline constexpr int kMaxPolygonVertices = 16;

// A bounded list of vertices on the stack. Capacity is a compile-time bound, checked in debug.
template <int Capacity>
class VertexList {
 public:
  // The storage is left uninitialised: only the first size() entries are ever read, and
  // zeroing hundreds of bytes per overlap query would cost more than the query itself.
  constexpr VertexList() {}
  constexpr VertexList(const VertexList& other) : n_(other.n_) { copy_from(other); }
  constexpr VertexList& operator=(const VertexList& other) {
    n_ = other.n_;
    copy_from(other);
    return *this;
  }

  constexpr int size() const { return n_; }
  constexpr bool empty() const { return n_ == 0; }
  constexpr void clear() { n_ = 0; }
  constexpr void push_back(Vec2 p) {
    assert(n_ < Capacity);
    v_[n_++] = p;
  }
  constexpr void pop_back() { --n_; }
  constexpr Vec2& operator[](int i) { return v_[i]; }
  constexpr Vec2 operator[](int i) const { return v_[i]; }
  constexpr Vec2 back() const { return v_[n_ - 1]; }
  constexpr const Vec2* begin() const { return v_; }
  constexpr const Vec2* end() const { return v_ + n_; }
  std::span<const Vec2> span() const { return {v_, static_cast<size_t>(n_)}; }
  static constexpr int capacity() { return Capacity; }

 private:
  constexpr void copy_from(const VertexList& other) {
    for (int i = 0; i < n_; ++i) v_[i] = other.v_[i];
  }

  // The count first: a short list is then read in one or two cache lines, not two plus the
  // line at the end of the storage where the count would be.
  int n_ = 0;
  union {
    Vec2 v_[Capacity];
  };
};

class ConvexPolygon {
 public:
  ConvexPolygon() = default;

  // For vertices the engine made itself and knows to be convex and counter-clockwise.
  static ConvexPolygon trusted(std::span<const Vec2> vertices);
  // For vertices from outside: throws std::invalid_argument naming `what` and the defect.
  static ConvexPolygon validated(std::span<const Vec2> vertices, std::string_view what);

  int size() const { return v_.size(); }
  Vec2 operator[](int i) const { return v_[i]; }
  const Vec2* begin() const { return v_.begin(); }
  const Vec2* end() const { return v_.end(); }
  std::span<const Vec2> vertices() const { return v_.span(); }

  // The same polygon with every vertex mapped by `t` (rigid maps keep it convex and CCW).
  ConvexPolygon transformed(const RigidTransform& t) const;
  ConvexPolygon translated(Vec2 offset) const;
  // This polygon becomes `local` turned by `r`, in place, and returns its bounding box: the
  // step's one pass over each turning body's vertices (what transformed() and bounding_box()
  // give, to the bit, without the temporary and the second pass).
  Aabb assign_rotated(const ConvexPolygon& local, Rotation r);

 private:
  VertexList<kMaxPolygonVertices> v_;
};

// The axis-aligned rectangle [lo.x, hi.x] x [lo.y, hi.y] (lo < hi).
ConvexPolygon rectangle(Vec2 lo, Vec2 hi);
// A regular polygon of `sides` vertices on a circle of `circumradius` about `center`, the
// first at angle `rotation` (rad).
ConvexPolygon regular_polygon(int sides, double circumradius, Vec2 center = {}, double rotation = 0.0);

// Why these vertices are not a valid convex CCW polygon, or an empty string if they are.
// Checks, in order: vertex count, finite coordinates, repeated vertices, orientation,
// collinear vertices, convexity (every turn to the left, winding once).
std::string convex_polygon_defect(std::span<const Vec2> vertices);

// Signed area (> 0 for counter-clockwise vertices). Evaluated relative to the first vertex,
// so that a small polygon far from the origin keeps its precision.
double signed_area(std::span<const Vec2> vertices);
// Area centroid. Requires a non-zero area.
Vec2 centroid(std::span<const Vec2> vertices);
// Both in one pass (the overlap kernel needs both).
struct AreaCentroid {
  double area = 0.0;
  Vec2 centroid;
};
AreaCentroid area_and_centroid(std::span<const Vec2> vertices);
Aabb bounding_box(std::span<const Vec2> vertices);

// What the dynamics needs of a grain's shape, per unit depth out of plane.
struct PolygonProperties {
  double area = 0.0;              // m^2
  Vec2 centroid;                  // m
  double polar_moment = 0.0;      // J = integral of |r - c|^2 dA about the centroid, m^4
  double mean_vertex_distance = 0.0;  // a_i of docs/model.md section 2: mean |v - c|, m
};
PolygonProperties polygon_properties(std::span<const Vec2> vertices);

}  // namespace kerf
