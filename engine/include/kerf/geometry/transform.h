// Rigid transforms (rotation then translation) of points in the plane.
#pragma once

#include <cmath>

#include "kerf/geometry/vec2.h"

namespace kerf {

struct Rotation {
  double c = 1.0;  // cos(angle)
  double s = 0.0;  // sin(angle)

  static Rotation from_angle(double angle) { return {std::cos(angle), std::sin(angle)}; }
  constexpr Vec2 apply(Vec2 p) const { return {c * p.x - s * p.y, s * p.x + c * p.y}; }
  constexpr Vec2 apply_inverse(Vec2 p) const { return {c * p.x + s * p.y, -s * p.x + c * p.y}; }
};

// p -> R p + t: a body's frame (centroid at the origin) to the world or to a pair frame.
struct RigidTransform {
  Rotation rotation;
  Vec2 translation;

  static RigidTransform from(double angle, Vec2 t) { return {Rotation::from_angle(angle), t}; }
  constexpr Vec2 apply(Vec2 p) const { return rotation.apply(p) + translation; }
  constexpr Vec2 apply_inverse(Vec2 p) const { return rotation.apply_inverse(p - translation); }
};

}  // namespace kerf
