#include "kerf/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

ConvexPolygon ConvexPolygon::trusted(std::span<const Vec2> vertices) {
  assert(vertices.size() >= kMinPolygonVertices && vertices.size() <= kMaxPolygonVertices);
  ConvexPolygon p;
  for (Vec2 v : vertices) p.v_.push_back(v);
  return p;
}

ConvexPolygon ConvexPolygon::validated(std::span<const Vec2> vertices, std::string_view what) {
  std::string defect = convex_polygon_defect(vertices);
  if (!defect.empty()) throw std::invalid_argument(std::string(what) + ": " + defect);
  return trusted(vertices);
}

ConvexPolygon ConvexPolygon::transformed(const RigidTransform& t) const {
  ConvexPolygon p;
  for (Vec2 v : v_) p.v_.push_back(t.apply(v));
  return p;
}

Aabb ConvexPolygon::assign_rotated(const ConvexPolygon& local, Rotation r) {
  // A vertex (x, y) as one pair of lanes: (c x + s (-y), c y + s x) is Rotation::apply to the
  // bit (negation is exact, addition commutes), and the box's lo and hi are one min and one
  // max per vertex. gcc 12 leaves the scalar form as two dependent chains per coordinate, and
  // this runs for every turning body every step (a fifth of the reference scene's step).
  using Pair = double __attribute__((vector_size(16)));
  const Pair c = {r.c, r.c}, s = {r.s, r.s}, flip = {-1.0, 1.0};
  const auto turn = [&](Vec2 p) {
    const Pair v = {p.x, p.y}, swapped = {p.y, p.x};
    return c * v + s * (swapped * flip);
  };
  const int n = local.size();  // >= 3
  Pair lo = turn(local[0]), hi = lo;
  v_.clear();
  v_.push_back({lo[0], lo[1]});
  for (int i = 1; i < n; ++i) {
    const Pair turned = turn(local[i]);
    v_.push_back({turned[0], turned[1]});
    lo = turned < lo ? turned : lo;
    hi = turned > hi ? turned : hi;
  }
  return {{lo[0], lo[1]}, {hi[0], hi[1]}};
}

ConvexPolygon ConvexPolygon::translated(Vec2 offset) const {
  ConvexPolygon p;
  for (Vec2 v : v_) p.v_.push_back(v + offset);
  return p;
}

ConvexPolygon rectangle(Vec2 lo, Vec2 hi) {
  const Vec2 v[] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  return ConvexPolygon::trusted(v);
}

ConvexPolygon regular_polygon(int sides, double circumradius, Vec2 center, double rotation) {
  Vec2 v[kMaxPolygonVertices];
  for (int k = 0; k < sides; ++k) {
    const double a = rotation + 2.0 * std::numbers::pi * k / sides;
    v[k] = center + Vec2{circumradius * std::cos(a), circumradius * std::sin(a)};
  }
  return ConvexPolygon::trusted(std::span<const Vec2>(v, sides));
}

std::string convex_polygon_defect(std::span<const Vec2> v) {
  const int n = static_cast<int>(v.size());
  if (n < kMinPolygonVertices || n > kMaxPolygonVertices) {
    return "has " + std::to_string(n) + " vertices; allowed " +
           std::to_string(kMinPolygonVertices) + " to " + std::to_string(kMaxPolygonVertices);
  }
  for (int i = 0; i < n; ++i) {
    if (!is_finite(v[i])) {
      return "vertex " + std::to_string(i) + " = (" + format_number(v[i].x) + ", " + format_number(v[i].y) +
             ") is not finite; coordinates must be finite numbers";
    }
  }
  // Scale for relative tolerances: the size of the polygon's bounding box.
  const Aabb box = bounding_box(v);
  const double extent = std::max(box.width(), box.height());
  if (!(extent > 0.0)) return "all vertices coincide; a polygon needs a non-zero area";
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (norm(v[j] - v[i]) <= 1e-12 * extent) {
      return "vertices " + std::to_string(i) + " and " + std::to_string(j) +
             " coincide (distance " + format_number(norm(v[j] - v[i])) + "); vertices must be distinct";
    }
  }
  const double area = signed_area(v);
  if (area < 0.0) return "vertices are clockwise (signed area " + format_number(area) + "); counter-clockwise required";
  // sin of the turning angle at each vertex: > 0 is a left turn.
  double winding = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 e0 = v[i] - v[(i + n - 1) % n];
    const Vec2 e1 = v[(i + 1) % n] - v[i];
    const double s = cross(e0, e1) / (norm(e0) * norm(e1));
    if (std::abs(s) <= 1e-10 && dot(e0, e1) > 0.0) {
      return "vertex " + std::to_string(i) + " is collinear with its neighbours (sin of turn " +
             format_number(s) + "); remove it";
    }
    if (s <= 0.0) {
      return "not convex at vertex " + std::to_string(i) + " (turns right, sin of turn " + format_number(s) +
             "); every turn must be to the left";
    }
    winding += std::atan2(cross(e0, e1), dot(e0, e1));
  }
  // All left turns but winding twice or more: a self-intersecting star, not convex.
  if (std::abs(winding - 2.0 * std::numbers::pi) > 1e-6) {
    return "winds " + format_number(winding / (2.0 * std::numbers::pi)) +
           " times around its interior; a convex polygon winds exactly once";
  }
  return {};
}

double signed_area(std::span<const Vec2> v) {
  const int n = static_cast<int>(v.size());
  double twice = 0.0;
  for (int i = 1; i + 1 < n; ++i) twice += cross(v[i] - v[0], v[i + 1] - v[0]);
  return 0.5 * twice;
}

AreaCentroid area_and_centroid(std::span<const Vec2> v) {
  // Fan of triangles from the first vertex, in coordinates relative to it.
  const int n = static_cast<int>(v.size());
  double twice_area = 0.0;
  Vec2 sum;
  for (int i = 1; i + 1 < n; ++i) {
    const Vec2 p = v[i] - v[0];
    const Vec2 q = v[i + 1] - v[0];
    const double c = cross(p, q);
    twice_area += c;
    sum += c * (p + q);
  }
  return {0.5 * twice_area, v[0] + (1.0 / (3.0 * twice_area)) * sum};
}

Vec2 centroid(std::span<const Vec2> v) { return area_and_centroid(v).centroid; }

Aabb bounding_box(std::span<const Vec2> v) {
  Aabb box{v[0], v[0]};
  for (Vec2 p : v.subspan(1)) {
    box.lo.x = std::min(box.lo.x, p.x);
    box.lo.y = std::min(box.lo.y, p.y);
    box.hi.x = std::max(box.hi.x, p.x);
    box.hi.y = std::max(box.hi.y, p.y);
  }
  return box;
}

PolygonProperties polygon_properties(std::span<const Vec2> v) {
  PolygonProperties out;
  out.area = signed_area(v);
  out.centroid = centroid(v);
  const int n = static_cast<int>(v.size());
  double polar12 = 0.0;  // 12 J, summed over the triangles (c, v_i, v_i+1)
  double distance_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 p = v[i] - out.centroid;
    const Vec2 q = v[(i + 1) % n] - out.centroid;
    polar12 += cross(p, q) * (dot(p, p) + dot(p, q) + dot(q, q));
    distance_sum += norm(p);
  }
  out.polar_moment = polar12 / 12.0;
  out.mean_vertex_distance = distance_sum / n;
  return out;
}

}  // namespace kerf
