// The slurry's forces on one grain (docs/model.md section 3, Eq. 3-5): drag, Saffman lift and
// shear torque in the Couette flow of couette.h. Pure functions: the world's step loop calls
// them per grain per step; nothing is allocated and the vertices are read once.
//
// The grain is a strip model: at each height y of its projected height h_i, the vertical
// extent from its lowest to its highest vertex [y_lo, y_hi] (docs/model.md), a plate of height
// dy and depth d_i out of plane meets the slip velocity
//
//   v_rel(y) = u(y) - v_x(y)                       (u from couette.h)
//   v_x(y)   = v_x - omega (y - y_c)               (the grain's own x-velocity at height y)
//   dF_x     = 1/2 rho_f c_d d_i v_rel(y) |v_rel(y)| dy
//
// v_x(y) is the rigid-body velocity of the grain's material at height y: the paper writes
// "v_grain_x", and a rotating grain's x-velocity varies with height. With it the torque brakes
// a grain spinning faster than the flow turns it (it settles at omega = -du/dy), where the
// centroid-only reading (SlipRotation::kIgnored, the paper taken literally) has a torque that
// does not depend on omega, so a grain in shear spins up without bound until a corner, swept
// at many m/s, drives into the wire (the reference scene at 20 m/s stopped so at 44 us).
//
// Only the extent enters, not the outline between it. The flow has no feedback: it is the
// same for every grain, whatever the grains do.
//
// Drag:   F_drag = integral over [y_lo, y_hi] of dF_x (along x).
// Torque: M = -integral (y - y_c) dF_x, counter-clockwise positive, about the centroid.
//   An x-force at height y has the z-moment cross(r, F) = -(y - y_c) F_x (the same cross
//   product the contact law uses): a push along +x above the centroid turns the grain
//   clockwise. The paper writes M = +integral (y - y_c) dF, which with counter-clockwise
//   positive angles spins a grain against the shear (a grain in a flow faster above it would
//   turn counter-clockwise, the wrong way for u increasing with y). The right-handed sign is
//   the default; ShearTorqueSign::kLiteralReading keeps the literal reading.
// Both integrals are closed forms: v_rel is linear in y, so v|v| is piecewise quadratic.
//   The interval is split at the root of v_rel when it lies inside, and each piece, where
//   v|v| = sign * v^2, is integrated exactly from its end values (no division by the shear
//   rate, so g -> 0 is exact, and no quadrature).
//
// Lift (Saffman 1965): F_lift = 6.46 eta a^2 |v_rel(y_c)| sqrt(|g| / nu_f),
//   nu_f = eta / rho_f, a = d_i / 2, v_rel at the centroid height y_c, along y.
//   Direction: the vector form of Saffman's force, 6.46 eta a^2 sqrt(1/(nu_f |g|)) *
//   (v_rel x omega) with the vorticity omega = -g e_z, has the y-component
//   F_y = 6.46 eta a^2 sqrt(|g| / nu_f) * sign(g) * v_rel(y_c).
//   For a wire moving along +x (g > 0) that is the model's rule, toward the wire (+y)
//   where the fluid leads the grain (v_rel > 0), and away from it (-y, toward the surface)
//   where the grain leads the fluid (v_rel < 0): Saffman's force changes sign with the slip
//   velocity, a grain faster than the fluid migrates to slower streamlines. The sign(g)
//   factor makes the rule mirror-symmetric: with the wire moving along -x (g < 0) the fluid
//   leads the grain when v_rel < 0 and the lift again points toward the wire. So reversing
//   wire and grain velocities flips drag and torque and leaves the lift unchanged.
//
// Drag law, a choice (docs/model.md section 3): the flat plate's constant c_d (DragLaw::kFlatPlate,
// the paper's), or Schiller-Naumann's particle drag, C_d = 24 / Re (1 + 0.15 Re^0.687), Re =
// rho_f |v| d_i / eta (DragLaw::kSchillerNaumann): at the slip Reynolds numbers of the kerf
// (~0.3-1.2) the flat plate is 20-80 times weaker (C_d / 1.1 = 77 at Re 0.3, 21 at 1.2). On a strip, C_d v|v| is
// 24 eta / (rho_f d_i) v (1 + 0.15 Re^0.687): linear in v but for the correction's slowly
// varying factor, which is taken at the strip's RMS slip over the grain's height (one power per
// grain), so that force and torque keep closed forms (exact for a grain without shear across it).
//
// What the model leaves out (the paper's, kept here): no drag on the grain's y-motion, no
// lift from the grain's rotation (Magnus), and u continued linearly outside the gap.
#pragma once

#include <span>

#include "kerf/geometry/polygon.h"
#include "kerf/geometry/vec2.h"
#include "physics/fluid/couette.h"

namespace kerf {

enum class ShearTorqueSign {
  kRightHanded,            // M = -integral (y - y_c) dF_x: the z-moment of the strip forces
  kLiteralReading,   // M = +integral (y - y_c) dF_x: the model's formula, literally
};

enum class SlipRotation {
  kRigidBody,  // v_rel(y) = u(y) - (v_x - omega (y - y_c)): the default
  kIgnored,    // v_rel(y) = u(y) - v_x: the paper literally; the torque ignores omega
};

enum class DragLaw {
  kFlatPlate,        // dF = 1/2 rho_f c_d d_i v|v| dy (the default)
  kSchillerNaumann,  // dF = 12 eta v (1 + 0.15 Re^0.687) dy
};

struct FluidModel {
  ShearTorqueSign torque_sign = ShearTorqueSign::kRightHanded;
  SlipRotation slip_rotation = SlipRotation::kRigidBody;
  DragLaw drag_law = DragLaw::kFlatPlate;
};

struct FluidLoad {
  double drag_x = 0.0;   // N, along x, acting at the centroid
  double lift_y = 0.0;   // N, along y (> 0 toward the wire)
  double torque = 0.0;   // N m, about the centroid, counter-clockwise positive

  Vec2 force() const { return {drag_x, lift_y}; }
};

// `vertices` and `centroid` in the world frame (only their y-coordinates matter), `velocity`
// the centroid's, `depth` the grain's size d_i (m), which is both its depth out of plane
// and, halved, Saffman's radius a. Throws std::invalid_argument naming the offending input if
// velocity, depth (> 0), a vertex or the centroid is not finite, the vertices have no
// vertical extent, or flow or slurry fail validate_couette_flow / validate_slurry_properties.
// `angular_velocity` (rad/s, counter-clockwise) enters with SlipRotation::kRigidBody only.
FluidLoad fluid_forces(std::span<const Vec2> vertices, Vec2 centroid, Vec2 velocity,
                       double angular_velocity, double depth, const CouetteFlow& flow,
                       const SlurryProperties& slurry, const FluidModel& model = {});

// What the flow gives every grain alike in one step: its shear rate g and the lift's
// copysign(sqrt(|g| / nu_f), g). Computed once per step for all grains (two divisions and a
// square root fewer per grain; the same values, so the same forces to the bit).
struct FlowFactors {
  double shear_rate = 0.0;    // g, 1/s
  double lift_factor = 0.0;   // 1/m
};
FlowFactors flow_factors(const CouetteFlow& flow, const SlurryProperties& slurry);
// fluid_forces for a grain given by its vertical extent [y_lo, y_hi] (all the closed forms
// need of its shape), with the factors of flow_factors(flow, slurry).
FluidLoad fluid_forces(double y_lo, double y_hi, Vec2 centroid, Vec2 velocity, double angular_velocity,
                       double depth, const CouetteFlow& flow, const SlurryProperties& slurry,
                       const FluidModel& model, const FlowFactors& factors);

// A grain that does not rotate.
inline FluidLoad fluid_forces(std::span<const Vec2> vertices, Vec2 centroid, Vec2 velocity,
                              double depth, const CouetteFlow& flow, const SlurryProperties& slurry,
                              const FluidModel& model = {}) {
  return fluid_forces(vertices, centroid, velocity, 0.0, depth, flow, slurry, model);
}

inline FluidLoad fluid_forces(const ConvexPolygon& polygon, Vec2 centroid, Vec2 velocity,
                              double depth, const CouetteFlow& flow,
                              const SlurryProperties& slurry, const FluidModel& model = {}) {
  return fluid_forces(polygon.vertices(), centroid, velocity, depth, flow, slurry, model);
}

// The rate at which the fluid does work on the grain, W: drag_x v_x + lift_y v_y + M omega
// (omega counter-clockwise, rad/s). For the energy ledger's work_fluid; negative when the
// fluid brakes the grain.
inline double fluid_power(const FluidLoad& load, Vec2 velocity, double angular_velocity) {
  return load.drag_x * velocity.x + load.lift_y * velocity.y + load.torque * angular_velocity;
}

}  // namespace kerf
