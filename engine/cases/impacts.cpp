#include "cases/impacts.h"

#include <cmath>
#include <numbers>

namespace kerf {

ImpactCase make_impact(const ImpactSpec& spec) {
  const double d = spec.size;
  ImpactCase c;
  BodySpec square;
  square.name = spec.corner_first ? "square (corner first)" : "square (flat)";
  square.kind = BodyKind::kFree;
  square.material = &builtin_material("SiC");
  square.depth = d;
  square.stiffness_size = d;
  square.velocity = {0.0, -spec.speed};
  const ConvexPolygon s = rectangle({-d / 2, -d / 2}, {d / 2, d / 2});
  const double gap = spec.initial_gap;
  if (spec.corner_first) {
    const ConvexPolygon turned = s.transformed(RigidTransform::from(std::numbers::pi / 4, {0.0, 0.0}));
    square.shape = turned.translated({0.0, d / std::sqrt(2.0) + gap});
  } else {
    square.shape = s.translated({0.0, d / 2 + gap});
  }
  BodySpec wall;
  wall.name = "wall";
  wall.kind = BodyKind::kFixed;
  wall.material = &builtin_material("steel");
  wall.depth = d;
  wall.shape = rectangle({-5 * d, -2 * d}, {5 * d, 0.0});
  wall.contact_length = d / std::sqrt(2.0);  // the square's a_i: a_i + a_j = 2 a
  c.bodies = {square, wall};
  c.options.integrator = spec.integrator;
  c.options.time_step = spec.time_step;
  c.options.contact.normal_restitution = spec.restitution;
  // Flat: the closed form is for the linear law, whose damping may pull while the square
  // leaves. Corner: the law as the engine uses it; an unclamped dashpot on this soft,
  // stiffening contact would hold the square back and never let it go.
  c.options.contact.clamp_tensile_normal_force = spec.corner_first;
  return c;
}

LinearContact flat_impact_closed_form(const ImpactSpec& spec) {
  ImpactSpec flat = spec;
  flat.corner_first = false;
  flat.time_step = 1e-12;
  const ImpactCase c = make_impact(flat);
  const World w(c.bodies, c.options);
  const PairParameters p = w.pair_parameters(0, 1);
  LinearContact l;
  const double k_eff = p.normal_stiffness * spec.size / p.contact_length_sum;  // A0 = d * delta
  l.omega = std::sqrt(k_eff / w.mass(0));
  // A dashpot sized on the contact's stiffness has the flat face's ratio on k_eff itself.
  l.damping_ratio = p.damping_sizing == DampingSizing::kContactStiffness
                        ? p.damping_ratio
                        : p.normal_damping / (2.0 * std::sqrt(w.mass(0) * k_eff));
  const double root = std::sqrt(1.0 - l.damping_ratio * l.damping_ratio);
  l.contact_time = std::numbers::pi / (l.omega * root);
  l.restitution = std::exp(-std::numbers::pi * l.damping_ratio / root);
  return l;
}

ImpactOutcome run_impact(const ImpactSpec& spec) {
  const ImpactCase c = make_impact(spec);
  World w(c.bodies, c.options);
  // A corner contact is far softer than the stiffest-pair estimate t_c: allow 500 of them.
  const double horizon = 500.0 * std::max(w.time_step_choice().contact_time, 100 * w.dt());
  double t_start = -1.0, t_end = -1.0;
  while (w.time() < horizon && t_end < 0) {
    w.step();
    const bool touching = !w.contacts().empty();
    // Contact begins and ends, to half a step, in the middle of the step that saw it change.
    if (touching && t_start < 0) t_start = w.time() - 0.5 * w.dt();
    if (!touching && t_start >= 0) t_end = w.time() - 0.5 * w.dt();
  }
  return {w.velocity(0).y / spec.speed, t_end - t_start, w.steps()};
}

}  // namespace kerf
