#include "contact/contact_law.h"

#include <algorithm>
#include <cmath>

namespace kerf {

namespace {

double extent_along(const OverlapPolygon& polygon, Vec2 direction) {
  double lo = INFINITY, hi = -INFINITY;
  for (Vec2 p : polygon) {
    const double s = dot(p, direction);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return hi > lo ? hi - lo : 0.0;
}

struct NormalPart {
  double elastic = 0.0;
  double damping_coefficient = 0.0;  // b, N s/m
  double plastic_work = 0.0;
  bool yielding = false;
};

NormalPart area_law(const Overlap& o, const PairParameters& pair) {
  NormalPart n;
  n.elastic = pair.normal_stiffness * o.area / pair.contact_length_sum;
  if (pair.damping_sizing == DampingSizing::kNormalStiffness) {
    n.damping_coefficient = pair.normal_damping;
    return n;
  }
  // The shape of the overlap sets the force's exponent in the depth: chord x depth / area is 1
  // for a strip (flat face) and 2 for a triangle (corner), and the damping ratio that gives
  // the nominal restitution runs between the two.
  const double chord = contact_chord(o);
  const double depth = contact_depth(o);
  const double exponent = o.area > 0.0 ? std::clamp(chord * depth / o.area, 1.0, 2.0) : 1.0;
  const double zeta = pair.damping_ratio + (exponent - 1.0) * (pair.damping_ratio_corner - pair.damping_ratio);
  n.damping_coefficient = zeta * pair.damping_scale * std::sqrt(chord);
  return n;
}

NormalPart plastic_law(const Overlap& o, const PairParameters& pair, ContactHistory& history, double share) {
  NormalPart n;
  const double stiffness = share * pair.elastic_stiffness;
  const double depth = contact_depth(o);
  const double trial = stiffness * (depth - history.plastic_depth);
  const double yield = pair.yield_force_per_chord * contact_chord(o);
  if (trial > yield) {
    // Beyond the yield force the indentation deepens plastically: the elastic spring keeps
    // the yield force, and the rest of the depth is permanent.
    const double plastic_depth = depth - yield / stiffness;
    n.plastic_work = yield * (plastic_depth - history.plastic_depth);
    history.plastic_depth = plastic_depth;
    n.elastic = yield;
    n.yielding = true;
    return n;
  }
  if (trial > 0.0) {
    n.elastic = trial;
    n.damping_coefficient = std::sqrt(share) * pair.elastic_damping;
  }
  return n;
}

}  // namespace

double contact_chord(const Overlap& o) {
  if (o.normal_source == NormalSource::kCrossingChord) return norm(o.p2 - o.p1);
  return extent_along(o.polygon, o.tangent);
}

double contact_depth(const Overlap& o) {
  // The thickest line across the overlap along the normal: at a vertex, to the opposite side
  // at the same position along the tangent. Not the extent along the normal: a strip whose
  // chord runs corner to corner (a face hanging over a piece's edge) has its normal tilted by
  // depth / chord, and its extent would count the strip's length times that tilt, twice its
  // thickness.
  // Each vertex's coordinates along the tangent and the normal, once: the search below is
  // over every vertex and edge, and these are the same dot products it would take each time.
  const OverlapPolygon& p = o.polygon;
  const int n = static_cast<int>(p.size());
  double along[kMaxOverlapVertices], across[kMaxOverlapVertices];
  for (int k = 0; k < n; ++k) {
    along[k] = dot(p[k], o.tangent);
    across[k] = dot(p[k], o.normal);
  }
  double thickest = 0.0;
  for (int k = 0; k < n; ++k) {
    const double s = along[k], u = across[k];
    for (int e = 0; e < n; ++e) {
      const int f = e + 1 == n ? 0 : e + 1;
      const double sa = along[e], sb = along[f];
      if (!((sa <= s && s <= sb) || (sb <= s && s <= sa)) || sa == sb) continue;
      const double ua = across[e], ub = across[f];
      thickest = std::max(thickest, std::abs(ua + (ub - ua) * (s - sa) / (sb - sa) - u));
    }
  }
  return thickest;
}

ContactForce evaluate_contact(const Overlap& overlap, const PairParameters& pair,
                              const BodyMotion& a, const BodyMotion& b, double dt,
                              ContactHistory& history, double stiffness_share) {
  ContactForce f;
  const Vec2 c = overlap.centroid;
  const Vec2 n = overlap.normal;
  const Vec2 t = overlap.tangent;
  const Vec2 relative = b.velocity_at(c) - a.velocity_at(c);
  f.approach_speed = -dot(relative, n);
  f.sliding_velocity = dot(relative, t);

  const NormalPart normal =
      pair.law == NormalLaw::kPlastic ? plastic_law(overlap, pair, history, stiffness_share) : area_law(overlap, pair);
  f.normal_elastic = normal.elastic;
  f.normal_damping = normal.damping_coefficient * f.approach_speed;
  f.plastic_work = normal.plastic_work;
  f.yielding = normal.yielding;
  f.normal_force = f.normal_elastic + f.normal_damping;
  if (pair.clamp_tensile_normal_force && f.normal_force < 0.0) f.normal_force = 0.0;

  double& s = history.tangential_displacement;
  s += f.sliding_velocity * dt;
  // The plastic law's tangential spring is shared over the grain's patch as its normal one is.
  const bool shared = pair.law == NormalLaw::kPlastic;
  const double k_t = shared ? stiffness_share * pair.tangential_stiffness : pair.tangential_stiffness;
  const double b_t = shared ? std::sqrt(stiffness_share) * pair.tangential_damping : pair.tangential_damping;
  f.tangential_stiffness = k_t;
  f.tangential_damping = b_t;
  double ft = -(k_t * s + b_t * f.sliding_velocity);
  const double cap = pair.friction * std::abs(f.normal_force);
  if (std::abs(ft) > cap) {
    ft = std::copysign(cap, ft);
    // The spring alone holds what friction holds (Cundall-Strack). LAMMPS' granular styles
    // leave room for the dashpot instead (k s + b v = cap); but when the dashpot alone exceeds
    // the cap, as in fast sliding, that turns the spring against the motion and stores energy
    // no contact has (found by the energy guard at 50 m/s). With k_t = 0 there is no spring.
    if (k_t > 0.0) s = -ft / k_t;
    f.sliding = true;
  }
  f.tangential_force = ft;

  f.force_on_b = f.normal_force * n + ft * t;
  f.torque_on_b = cross(c - b.center, f.force_on_b);
  f.torque_on_a = cross(c - a.center, -f.force_on_b);
  return f;
}

}  // namespace kerf
