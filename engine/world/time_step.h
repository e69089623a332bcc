// The time step: from the stiffest pair the scene can produce, or as the user gives it.
//
// For a pair, the area law behaves like a spring k_eff = k_n * chord / (a_i + a_j) on the
// penetration (exactly so for a flat face); the chord is at most the smaller body's diameter,
// which bounds k_eff. The plastic law's stiffest branch is its elastic one, k_eff = E* D. With the reduced mass m_eff, omega_0 = sqrt(k_eff / m_eff); a contact
// at the rim of a body also turns it, at sqrt(k_eff r^2 / I). The larger of these sets the
// contact time t_c = pi / (omega_0 sqrt(1 - zeta^2)), and dt = t_c / N (N = 50 by default).
#pragma once

#include "world/world.h"

namespace kerf {

struct PairTiming {
  double omega = 0.0;         // the faster of the translational and rotational frequencies, 1/s
  double damping_ratio = 0.0; // of the effective spring
  double contact_time = 0.0;  // t_c, s
};

PairTiming pair_timing(const World& world, int i, int j);

// Searches, for every body that can move, the partners that make the stiffest pair: the
// stiffest body, the lightest body, and every wall. O(N * walls).
TimeStepChoice choose_time_step(const World& world, double given_dt, int steps_per_collision);

}  // namespace kerf
