// A free grain in the slurry's Couette flow, run by the world with the slurry module (not the
// fluid functions alone): it is carried at the flow's speed at its centre and turns at the rate
// the model predicts (docs/model.md section 3: with the grain's spin in the slip, every strip
// of it moves with the fluid only when v_x = u(y_c) and omega = -du/dy = -g).
//   - Schiller-Naumann drag is viscous: the grain reaches that state exponentially, in ~10 us.
//   - The flat plate's drag is quadratic in the slip, so the approach is algebraic: with e the
//     spin's distance from -g, a square of side L feels the strip torque -k e|e| h^4 / 32
//     (k = rho_f c_d L / 2, h its vertical extent) against I = rho L^5 / 6, so that
//     e(t) = e0 / (1 + c e0 t), c = 3 rho_f c_d / (32 rho_grain) for h = L.
// A grain started off the flow's speed would be lifted (Saffman) while the fluid leads it, and
// the model has no drag on vertical motion: the tests start it at the flow's speed.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "contact/material.h"
#include "physics/fluid/slurry_module.h"
#include "world/world.h"

namespace kerf {
namespace {

constexpr double kSize = 12.8e-6;
constexpr double kGap = 60e-6;         // surface top at 0, wire underside at 60 um
constexpr double kWireSpeed = 10.0;
constexpr double kShear = kWireSpeed / kGap;  // g, 1/s

// The surface, a square grain of side kSize centred at `centre` (moving at `velocity`,
// spinning at `spin`), and the wire held at its height (a fixed gap, a fixed flow).
World couette(Vec2 centre, Vec2 velocity, double spin, DragLaw law, double dt) {
  std::vector<BodySpec> bodies;
  BodySpec surface;
  surface.name = "surface";
  surface.kind = BodyKind::kFixed;
  surface.shape = rectangle({-200e-6, -20e-6}, {200e-6, 0.0});
  surface.material = &builtin_material("Si");
  surface.depth = kSize;
  bodies.push_back(surface);
  BodySpec grain;
  grain.name = "grain";
  grain.kind = BodyKind::kFree;
  grain.shape = rectangle(centre - Vec2{kSize / 2, kSize / 2}, centre + Vec2{kSize / 2, kSize / 2});
  grain.material = &builtin_material("SiC");
  grain.depth = grain.stiffness_size = kSize;
  grain.velocity = velocity;
  grain.angular_velocity = spin;
  bodies.push_back(grain);
  BodySpec wire;
  wire.name = "wire";
  wire.kind = BodyKind::kPrescribed;
  wire.shape = rectangle({-200e-6, kGap}, {200e-6, kGap + 20e-6});
  wire.material = &builtin_material("steel");
  wire.depth = kSize;
  wire.velocity = {kWireSpeed, 0.0};
  bodies.push_back(wire);
  FluidModel model;
  model.drag_law = law;
  std::vector<std::unique_ptr<ForceModule>> modules;
  modules.push_back(std::make_unique<SlurryModule>(SlurryProperties{}, model, 2, 10e-6, 0.0));
  WorldOptions o;
  o.time_step = dt;
  return World(std::move(bodies), o, std::move(modules));
}

// Moving with the flow at its centre (no slip there, so no drag and no lift), not yet turning:
// the shear torque spins it up to -g, exponentially under Schiller-Naumann's viscous drag.
TEST(CouetteDrift, SchillerNaumannTurnsAGrainToMinusTheShearRate) {
  const double y = 0.5 * kGap;
  World w = couette({0.0, y}, {kShear * y, 0.0}, 0.0, DragLaw::kSchillerNaumann, 2e-9);
  while (w.time() < 3e-5) w.step();
  EXPECT_NEAR(w.angular_velocity(1), -kShear, 1e-6 * kShear);
  EXPECT_NEAR(w.velocity(1).x, kShear * w.position(1).y, 1e-6 * kWireSpeed);
  EXPECT_NEAR(w.position(1).y, y, 1e-9);
}

// The flat plate's quadratic drag: the same approach is algebraic, e(t) -> 1 / (c' t). A square
// turning fast has the vertical extent L (|cos| + |sin|), whose fourth power averages 2.773 L^4
// over a turn, so c' = 2.773 c; after 6 ms the spin is within 2 % of -g.
TEST(CouetteDrift, FlatPlateTurnsAGrainToMinusTheShearRateAlgebraically) {
  const double y = 0.5 * kGap;
  World w = couette({0.0, y}, {kShear * y, 0.0}, 0.0, DragLaw::kFlatPlate, 1e-8);
  const double c = 2.773 * 3.0 * 1120.0 * 1.1 / (32.0 * 3210.0);
  const double t_end = 6e-3;
  while (w.time() < t_end) w.step();
  const double excess = w.angular_velocity(1) + kShear;
  EXPECT_NEAR(w.angular_velocity(1), -kShear, 0.02 * kShear);
  EXPECT_GT(excess, 0.0) << "it approaches from below, never overshooting";
  EXPECT_NEAR(excess * w.time(), 1.0 / c, 0.15 / c);
  EXPECT_NEAR(w.velocity(1).x, kShear * w.position(1).y, 1e-6 * kWireSpeed);
  EXPECT_NEAR(w.position(1).y, y, 1e-9);
}

}  // namespace
}  // namespace kerf
