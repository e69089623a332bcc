// The contact force between two overlapping polygons (docs/model.md section 2, Eq. 1-2).
//
//   Fn = F_elastic + b vn                        normal, repulsive, vn the approach speed
//   Ft = -(k_t s_t + b_t vt), |Ft| <= mu Fn      tangential spring + dashpot, Coulomb cap
//
// The elastic part is one of two laws (PairParameters::law):
//   area:    F_elastic = k_n A0 / (a_i + a_j), the overlap-area law of the paper;
//   plastic: for a pair with a material that yields (the silicon surface), the force of an
//            elastic-perfectly-plastic spring on the penetration depth delta (the overlap's
//            extent along the normal): elastic at k_e = E* D while below the yield force
//            H D c (c the contact chord, D the contact's length out of plane), at the yield
//            force while loading beyond it, the plastic depth growing so that unloading and
//            reloading are elastic again (docs/model.md section 2.4). The plastic work is
//            reported for the energy ledger.
// The dashpot b is sized on the contact's own tangent stiffness (k_n c / (a_i + a_j) for the
// area law, k_e for the plastic law's elastic branch) with the damping ratio of its shape, so
// that flat faces and corners rebound with the nominal restitution; it does not act while the
// contact yields. DampingSizing::kNormalStiffness keeps model 2's b fixed on k_n.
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
  double plastic_depth = 0.0;            // the plastic law's permanent indentation, m
};

struct ContactForce {
  Vec2 force_on_b;             // the force on a is its negative
  double torque_on_a = 0.0;    // about a's centre
  double torque_on_b = 0.0;    // about b's centre
  double normal_force = 0.0;   // Fn >= 0 (when clamped)
  double normal_elastic = 0.0;     // the elastic (or yield) force, without the dashpot
  double normal_damping = 0.0;     // b vn (before the clamp)
  double tangential_force = 0.0;   // Ft along e_t, on b
  double approach_speed = 0.0;     // vn, > 0 while closing
  double sliding_velocity = 0.0;   // vt, b relative to a along e_t
  double plastic_work = 0.0;       // J dissipated by yielding in this evaluation
  double tangential_stiffness = 0.0;  // k_t and b_t as applied (the plastic law's are shared)
  double tangential_damping = 0.0;
  bool sliding = false;            // the Coulomb cap binds
  bool yielding = false;           // the plastic law is at its yield force
};

// The length of the contact line: the chord between the two boundary crossings, or, where the
// boundaries do not cross exactly twice, the overlap's extent along the tangent.
double contact_chord(const Overlap& overlap);
// The penetration depth: the overlap's largest thickness along the normal (for a corner, the
// depth of its tip; for a face, the strip's thickness).
double contact_depth(const Overlap& overlap);

// `dt` is the step over which the relative tangential motion adds to the history.
// `stiffness_share` (0, 1] scales the plastic law's elastic stiffness: this contact's part of
// its grain's contact patch (the world shares E* D over the patch by chord).
ContactForce evaluate_contact(const Overlap& overlap, const PairParameters& pair,
                              const BodyMotion& a, const BodyMotion& b, double dt,
                              ContactHistory& history, double stiffness_share = 1.0);

}  // namespace kerf
