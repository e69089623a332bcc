// Bodies and worlds the world tests build.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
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

inline ConvexPolygon rect(Vec2 lo, Vec2 hi) { return rectangle(lo, hi); }

inline ConvexPolygon regular(int sides, double circumradius, Vec2 center, double rotation) {
  return regular_polygon(sides, circumradius, center, rotation);
}

// A free grain of size d (depth d, stiffness size d), as docs/model.md section 1 describes.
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

// ---- added for the corner, gas, oblique, seam and determinism tests ----------------------------

// SiC with friction 0 (a gas without tangential forces); static, since bodies keep a pointer.
inline const Material& frictionless_sic() {
  static const Material m = [] {
    Material f = *find_builtin_material("SiC");
    f.name = "SiC (frictionless)";
    f.friction = 0.0;
    return f;
  }();
  return m;
}

// Random numbers that are the same on every platform: mt19937_64 is fully specified, but the
// standard distributions are not, and a pinned digest must not depend on the library.
class PortableRandom {
 public:
  explicit PortableRandom(uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {  // 53 random bits in [0, 1), then scaled
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }
  int integer(int lo, int hi) {  // in [lo, hi]
    return lo + static_cast<int>(engine_() % static_cast<uint64_t>(hi - lo + 1));
  }

 private:
  std::mt19937_64 engine_;
};

// A body pressed along y by a constant load while its x velocity is held (the wire of
// docs/model.md section 1): kLoadControlled, not rotating.
inline BodySpec pressed_wall(std::string name, ConvexPolygon shape, double depth, double load,
                             double x_speed, const Material* material = &steel()) {
  BodySpec b;
  b.name = std::move(name);
  b.kind = BodyKind::kLoadControlled;
  b.shape = shape;
  b.material = material;
  b.depth = depth;
  b.load_axis = Axis::kY;
  b.load = load;
  b.velocity = {x_speed, 0.0};
  return b;
}

}  // namespace kerf::testing
