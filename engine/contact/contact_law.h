// The contact force between two overlapping polygons (physics.md section 2, Eq. 1-2).
//
//   Fn = k_n A0 / (a_i + a_j) + b_n vn          normal, repulsive, vn the approach speed
//   Ft = -(k_t s_t + b_t vt), |Ft| <= mu Fn      tangential spring + dashpot, Coulomb cap
//
// s_t is the tangential displacement accumulated over the contact's life (its history, kept
// by the caller from step to step and dropped when the contact ends). When the cap binds, s_t
// is reset so that the spring alone gives the cap (Cundall-Strack): its energy never exceeds
// (mu Fn)^2 / (2 k_t), however fast the sliding. Both forces act at the overlap centroid c_O, so they
// also turn both bodies.
#pragma once

#include "contact/pair_parameters.h"
#include "geometry/overlap.h"

namespace kerf {

// A body's motion, in the same pair frame as the overlap.
struct BodyMotion {
  Vec2 center;                    // the centroid the torques are taken about
  Vec2 velocity;                  // of the centroid
  double angular_velocity = 0.0;  // rad/s, counter-clockwise

  Vec2 velocity_at(Vec2 p) const { return velocity + angular_velocity * perp(p - center); }
};

struct ContactHistory {
  double tangential_displacement = 0.0;  // s_t along e_t, m
};

struct ContactForce {
  Vec2 force_on_b;             // the force on a is its negative
  double torque_on_a = 0.0;    // about a's centre
  double torque_on_b = 0.0;    // about b's centre
  double normal_force = 0.0;   // Fn >= 0 (when clamped)
  double normal_elastic = 0.0;     // k_n A0/(a_i+a_j)
  double normal_damping = 0.0;     // b_n vn (before the clamp)
  double tangential_force = 0.0;   // Ft along e_t, on b
  double approach_speed = 0.0;     // vn, > 0 while closing
  double sliding_velocity = 0.0;   // vt, b relative to a along e_t
  bool sliding = false;            // the Coulomb cap binds
};

// `dt` is the step over which the relative tangential motion adds to the history.
ContactForce evaluate_contact(const Overlap& overlap, const PairParameters& pair,
                              const BodyMotion& a, const BodyMotion& b, double dt,
                              ContactHistory& history);

}  // namespace kerf
