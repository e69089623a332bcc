// Two-body impact cases with known behaviour: a square falling flat on a wall (a linear
// spring-dashpot: restitution and contact time in closed form) and corner-first (area ~
// penetration^2: a stiffening contact whose restitution depends on speed).
#pragma once

#include <vector>

#include "world/world.h"

namespace kerf {

struct ImpactSpec {
  double size = 12.8e-6;   // square side (and depth), m
  double speed = 1.0;      // impact speed, m/s
  double restitution = 0.5;
  bool corner_first = false;
  double initial_gap = 1e-9;  // m between square and wall at t = 0: sets the phase of the
                              // first contact within a step
  IntegratorKind integrator = IntegratorKind::kVelocityVerlet;
  double time_step = 0.0;  // 0: automatic
};

struct ImpactCase {
  std::vector<BodySpec> bodies;  // [0] the square, [1] the wall
  WorldOptions options;
};

ImpactCase make_impact(const ImpactSpec& spec);

// For the flat case: the closed form of the linear spring-dashpot the contact law reduces to.
struct LinearContact {
  double omega = 0.0;        // sqrt(k_eff / m), 1/s
  double damping_ratio = 0.0;
  double contact_time = 0.0;  // pi / (omega sqrt(1 - zeta^2)), s
  double restitution = 0.0;   // exp(-pi zeta / sqrt(1 - zeta^2))
};
LinearContact flat_impact_closed_form(const ImpactSpec& spec);

struct ImpactOutcome {
  double restitution = 0.0;   // rebound / impact normal speed
  double contact_time = 0.0;  // s
  long long steps = 0;
};

// Runs until the square has left the wall (at most 500 t_c), measuring both.
ImpactOutcome run_impact(const ImpactSpec& spec);

}  // namespace kerf
