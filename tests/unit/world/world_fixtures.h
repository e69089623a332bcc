// Bodies and worlds the world tests build.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "contact/material.h"
#include "world/world.h"

namespace kerf::testing {

inline const Material& sic() {
  static const Material m = *find_builtin_material("SiC");
  return m;
}
inline const Material& steel() {
  static const Material m = *find_builtin_material("steel");
  return m;
}

inline ConvexPolygon rect(Vec2 lo, Vec2 hi) {
  const Vec2 v[] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  return ConvexPolygon::trusted(v);
}

inline ConvexPolygon regular(int sides, double circumradius, Vec2 center, double rotation) {
  std::vector<Vec2> v;
  for (int k = 0; k < sides; ++k) {
    const double a = rotation + 2.0 * std::numbers::pi * k / sides;
    v.push_back(center + Vec2{circumradius * std::cos(a), circumradius * std::sin(a)});
  }
  return ConvexPolygon::trusted(v);
}

// A free grain of size d (depth d, stiffness size d), as physics.md section 1 describes.
inline BodySpec grain(std::string name, ConvexPolygon shape, double d, Vec2 velocity = {},
                      double spin = 0.0, const Material* material = &sic()) {
  BodySpec b;
  b.name = std::move(name);
  b.kind = BodyKind::kFree;
  b.shape = shape;
  b.material = material;
  b.depth = d;
  b.stiffness_size = d;
  b.velocity = velocity;
  b.angular_velocity = spin;
  return b;
}

// A fixed wall that takes the partner's size for its stiffness.
inline BodySpec wall(std::string name, ConvexPolygon shape, double depth,
                     const Material* material = &steel()) {
  BodySpec b;
  b.name = std::move(name);
  b.kind = BodyKind::kFixed;
  b.shape = shape;
  b.material = material;
  b.depth = depth;
  return b;
}

}  // namespace kerf::testing
