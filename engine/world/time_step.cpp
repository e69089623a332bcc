#include "world/time_step.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace kerf {

PairTiming pair_timing(const World& world, int i, int j) {
  const PairParameters p = world.pair_parameters(i, j);
  const double chord = 2.0 * std::min(world.circumradius(i), world.circumradius(j));
  // The plastic law's stiffest branch is its elastic one, k_e, whatever the chord.
  const double k_eff = p.law == NormalLaw::kPlastic ? p.elastic_stiffness
                                                    : p.normal_stiffness * chord / p.contact_length_sum;
  PairTiming t;
  double omega2 = std::isfinite(p.effective_mass) ? k_eff / p.effective_mass : 0.0;
  for (int b : {i, j}) {
    if (world.spec(b).kind != BodyKind::kFree) continue;
    const double r = world.circumradius(b);
    omega2 = std::max(omega2, k_eff * r * r / world.moment_of_inertia(b));
  }
  t.omega = std::sqrt(omega2);
  if (!(t.omega > 0.0)) return t;
  // A dashpot sized on the contact's stiffness has the flat face's ratio on the effective
  // spring; one sized on k_n (model 2) has b / (2 sqrt(m k_eff)) there.
  if (!std::isfinite(p.effective_mass)) {
    t.damping_ratio = 0.0;
  } else if (p.damping_sizing == DampingSizing::kContactStiffness || p.law == NormalLaw::kPlastic) {
    t.damping_ratio = p.damping_ratio;
  } else {
    t.damping_ratio = p.normal_damping / (2.0 * std::sqrt(p.effective_mass * k_eff));
  }
  const double zeta = std::min(t.damping_ratio, 0.99);
  t.contact_time = std::numbers::pi / (t.omega * std::sqrt(1.0 - zeta * zeta));
  return t;
}

TimeStepChoice choose_time_step(const World& world, double given_dt, int steps_per_collision) {
  const int n = world.body_count();
  // Candidate partners: the stiffest (largest Y d), the lightest, and every body that is not
  // free (walls, the wire, the surface).
  int stiffest = -1, lightest = -1;
  std::vector<int> walls;
  for (int b = 0; b < n; ++b) {
    const BodySpec& s = world.spec(b);
    if (!s.active) continue;
    if (s.kind != BodyKind::kFree) {
      walls.push_back(b);
      continue;
    }
    const double k = s.material->youngs_modulus * s.stiffness_size;
    if (stiffest < 0 || k > world.spec(stiffest).material->youngs_modulus * world.spec(stiffest).stiffness_size) {
      stiffest = b;
    }
    if (lightest < 0 || world.mass(b) < world.mass(lightest)) lightest = b;
  }
  double best = INFINITY;
  int best_i = -1, best_j = -1;
  PairTiming best_timing;
  for (int i = 0; i < n; ++i) {
    const BodyKind kind = world.spec(i).kind;
    if (kind != BodyKind::kFree && kind != BodyKind::kLoadControlled) continue;
    std::vector<int> partners = walls;
    if (stiffest >= 0) partners.push_back(stiffest);
    if (lightest >= 0) partners.push_back(lightest);
    for (int j : partners) {
      if (j == i) continue;
      const PairTiming t = pair_timing(world, i, j);
      if (t.contact_time > 0.0 && t.contact_time < best) {
        best = t.contact_time;
        best_i = i;
        best_j = j;
        best_timing = t;
      }
    }
  }

  TimeStepChoice c;
  std::ostringstream why;
  why.precision(4);
  if (best_i >= 0) {
    c.contact_time = best;
    why << "stiffest pair: body " << best_i << " ('" << world.spec(best_i).name << "') against body "
        << best_j << " ('" << world.spec(best_j).name << "'), omega_0 = " << best_timing.omega
        << " 1/s, zeta = " << best_timing.damping_ratio << ", t_c = " << best << " s; ";
  }
  if (given_dt > 0.0) {
    c.dt = given_dt;
    why << "dt = " << given_dt << " s as given";
    if (best_i >= 0) why << " (t_c / " << best / given_dt << ")";
  } else if (best_i >= 0) {
    c.dt = best / steps_per_collision;
    why << "dt = t_c / " << steps_per_collision << " = " << c.dt << " s";
  } else {
    c.dt = 1e-9;
    why << "no pair can collide; dt = 1e-9 s";
  }
  c.reason = why.str();
  return c;
}

}  // namespace kerf
