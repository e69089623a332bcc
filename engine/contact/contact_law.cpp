#include "contact/contact_law.h"

#include <cmath>

namespace kerf {

ContactForce evaluate_contact(const Overlap& overlap, const PairParameters& pair,
                              const BodyMotion& a, const BodyMotion& b, double dt,
                              ContactHistory& history) {
  ContactForce f;
  const Vec2 c = overlap.centroid;
  const Vec2 n = overlap.normal;
  const Vec2 t = overlap.tangent;
  const Vec2 relative = b.velocity_at(c) - a.velocity_at(c);
  f.approach_speed = -dot(relative, n);
  f.sliding_velocity = dot(relative, t);

  f.normal_elastic = pair.normal_stiffness * overlap.area / pair.contact_length_sum;
  f.normal_damping = pair.normal_damping * f.approach_speed;
  f.normal_force = f.normal_elastic + f.normal_damping;
  if (pair.clamp_tensile_normal_force && f.normal_force < 0.0) f.normal_force = 0.0;

  double& s = history.tangential_displacement;
  s += f.sliding_velocity * dt;
  double ft = -(pair.tangential_stiffness * s + pair.tangential_damping * f.sliding_velocity);
  const double cap = pair.friction * std::abs(f.normal_force);
  if (std::abs(ft) > cap) {
    ft = std::copysign(cap, ft);
    // The spring alone holds what friction holds (Cundall-Strack). LAMMPS' granular styles
    // leave room for the dashpot instead (k s + b v = cap); but when the dashpot alone exceeds
    // the cap, as in fast sliding, that turns the spring against the motion and stores energy
    // no contact has (found by the energy guard at 50 m/s). With k_t = 0 there is no spring.
    if (pair.tangential_stiffness > 0.0) s = -ft / pair.tangential_stiffness;
    f.sliding = true;
  }
  f.tangential_force = ft;

  f.force_on_b = f.normal_force * n + ft * t;
  f.torque_on_b = cross(c - b.center, f.force_on_b);
  f.torque_on_a = cross(c - a.center, -f.force_on_b);
  return f;
}

}  // namespace kerf
