#include "physics/fluid/fluid_forces.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

namespace {

// Saffman's coefficient (Saffman 1965, in the radius form 6.46 eta a^2 ...).
constexpr double kSaffman = 6.46;
// Schiller & Naumann (1933): C_d = 24 / Re (1 + 0.15 Re^0.687).
constexpr double kSchillerNaumann = 0.15;
constexpr double kSchillerNaumannExponent = 0.687;

// The slow path: names what is wrong. Kept out of line so that the force loop stays small.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] void throw_bad_input(
    Vec2 centroid, Vec2 velocity, double angular_velocity, double depth, bool vertices_finite, double extent,
    const CouetteFlow& flow, const SlurryProperties& slurry) {
  validate_slurry_properties(slurry);
  validate_couette_flow(flow);
  std::ostringstream s;
  s << "fluid_forces: ";
  if (!is_finite(velocity)) {
    s << "grain velocity = (" << format_number(velocity.x) << ", " << format_number(velocity.y)
      << ") m/s is not finite";
  } else if (!std::isfinite(angular_velocity)) {
    s << "grain angular velocity = " << format_number(angular_velocity) << " rad/s is not finite";
  } else if (!(std::isfinite(depth) && depth > 0.0)) {
    s << "depth d_i = " << format_number(depth) << " m is out of range; allowed (0, inf) m";
  } else if (!is_finite(centroid)) {
    s << "centroid = (" << format_number(centroid.x) << ", " << format_number(centroid.y)
      << ") m is not finite";
  } else if (!vertices_finite) {
    s << "a vertex y-coordinate is not finite";
  } else {
    s << "projected height y_hi - y_lo = " << format_number(extent)
      << " m is out of range; allowed (0, inf) m (fewer than two distinct heights)";
  }
  throw std::invalid_argument(s.str());
}

// The integrals over [s_lo, s_hi] (s = y - y_c, v linear in s, v_lo and v_hi its end values)
//   i0 = integral v|v| ds,   i1 = integral s v|v| ds.
struct SlipIntegrals {
  double i0 = 0.0;
  double i1 = 0.0;
};

SlipIntegrals slip_integrals(double s_lo, double s_hi, double v_lo, double v_hi) {
  const double height = s_hi - s_lo;
  if (v_lo * v_hi >= 0.0) {
    // One sign throughout (a zero at an end included): v|v| = sign v^2, a quadratic, and
    // s v^2 a cubic, integrated exactly from the end values.
    const double sign = (v_lo + v_hi >= 0.0) ? 1.0 : -1.0;
    const double ll = v_lo * v_lo, lh = v_lo * v_hi, hh = v_hi * v_hi;
    const double weight_lo = 3.0 * ll + 2.0 * lh + hh, weight_hi = ll + 2.0 * lh + 3.0 * hh;
    return {sign * height * (ll + lh + hh) / 3.0,
            sign * height * (s_lo * weight_lo + s_hi * weight_hi) / 12.0};
  }
  // The slip changes sign at s_r inside: split there. The root's distances from the ends,
  // height * |v_end| / (|v_lo| + |v_hi|), need no division by the shear rate.
  const double a = std::abs(v_lo), b = std::abs(v_hi);
  const double sign_hi = v_hi > 0.0 ? 1.0 : -1.0;  // the lower piece has the other sign
  const double part_lo = height * a / (a + b), part_hi = height * b / (a + b);
  const double s_r = s_lo + part_lo;
  // Over a piece from v = 0 to v = w of length L: integral v^2 = L w^2 / 3, and integral
  // s v^2 = L w^2 (s_0 + 3 s_w) / 12 (the same end-value forms with one end value zero).
  return {sign_hi * (part_hi * b * b - part_lo * a * a) / 3.0,
          sign_hi * (part_hi * b * b * (s_r + 3.0 * s_hi) - part_lo * a * a * (3.0 * s_lo + s_r)) /
              12.0};
}

// The same integrals of v itself (not v|v|): i0 = integral v ds, i1 = integral s v ds, exact
// for v linear in s (the trapezoid and its first moment).
SlipIntegrals linear_slip_integrals(double s_lo, double s_hi, double v_lo, double v_hi) {
  const double height = s_hi - s_lo;
  return {0.5 * height * (v_lo + v_hi), height * (s_lo * (2.0 * v_lo + v_hi) + s_hi * (v_lo + 2.0 * v_hi)) / 6.0};
}

}  // namespace

FlowFactors flow_factors(const CouetteFlow& flow, const SlurryProperties& slurry) {
  const double g = flow.shear_rate();
  return {g, std::copysign(std::sqrt(std::abs(g) / slurry.kinematic_viscosity()), g)};
}

FluidLoad fluid_forces(std::span<const Vec2> vertices, Vec2 centroid, Vec2 velocity,
                       double angular_velocity, double depth, const CouetteFlow& flow,
                       const SlurryProperties& slurry, const FluidModel& model) {
  // One pass: the vertical extent. Comparisons drop NaNs, so finiteness is tracked apart.
  double y_lo = INFINITY, y_hi = -INFINITY;
  bool vertices_finite = true;
  for (const Vec2& p : vertices) {
    y_lo = p.y < y_lo ? p.y : y_lo;
    y_hi = p.y > y_hi ? p.y : y_hi;
    vertices_finite = vertices_finite && std::isfinite(p.y);
  }
  if (!vertices_finite) [[unlikely]] {
    throw_bad_input(centroid, velocity, angular_velocity, depth, false, y_hi - y_lo, flow, slurry);
  }
  return fluid_forces(y_lo, y_hi, centroid, velocity, angular_velocity, depth, flow, slurry, model,
                      flow_factors(flow, slurry));
}

FluidLoad fluid_forces(double y_lo, double y_hi, Vec2 centroid, Vec2 velocity, double angular_velocity,
                       double depth, const CouetteFlow& flow, const SlurryProperties& slurry,
                       const FluidModel& model, const FlowFactors& factors) {
  const bool vertices_finite = std::isfinite(y_lo) && std::isfinite(y_hi);
  const double h = flow.gap();
  const bool ok = vertices_finite && y_hi > y_lo && std::isfinite(y_hi - y_lo) &&
                  is_finite(velocity) && std::isfinite(angular_velocity) && is_finite(centroid) &&
                  std::isfinite(depth) &&
                  depth > 0.0 && std::isfinite(flow.y_surface) && std::isfinite(flow.y_wire) &&
                  std::isfinite(flow.wire_speed) && std::isfinite(h) && h > 0.0 &&
                  std::isfinite(slurry.viscosity) && slurry.viscosity > 0.0 &&
                  std::isfinite(slurry.density) && slurry.density > 0.0 &&
                  std::isfinite(slurry.drag_coefficient) && slurry.drag_coefficient > 0.0;
  if (!ok) [[unlikely]] {
    throw_bad_input(centroid, velocity, angular_velocity, depth, vertices_finite, y_hi - y_lo, flow, slurry);
  }

  // Heights relative to the centroid: differences of nearby coordinates, exact to rounding
  // even far from the origin.
  const double g = factors.shear_rate;
  const double v_c = flow.u(centroid.y) - velocity.x;  // v_rel(y_c)
  const double s_lo = y_lo - centroid.y, s_hi = y_hi - centroid.y;
  // The slip's slope in s: the flow's shear, plus the grain's spin when its material's
  // velocity varies with height (v_x(s) = v_x - omega s).
  const double slope = model.slip_rotation == SlipRotation::kRigidBody ? g + angular_velocity : g;
  const double v_lo = v_c + slope * s_lo, v_hi = v_c + slope * s_hi;
  const double radius = 0.5 * depth;
  const double torque_sign = model.torque_sign == ShearTorqueSign::kRightHanded ? -1.0 : 1.0;
  FluidLoad load;
  if (model.drag_law == DragLaw::kSchillerNaumann) {
    const SlipIntegrals in = linear_slip_integrals(s_lo, s_hi, v_lo, v_hi);
    const double rms = std::sqrt((v_lo * v_lo + v_lo * v_hi + v_hi * v_hi) / 3.0);
    const double reynolds = slurry.density * rms * depth / slurry.viscosity;
    const double k = 12.0 * slurry.viscosity * (1.0 + kSchillerNaumann * std::pow(reynolds, kSchillerNaumannExponent));
    load.drag_x = k * in.i0;
    load.torque = torque_sign * k * in.i1;
  } else {
    const SlipIntegrals in = slip_integrals(s_lo, s_hi, v_lo, v_hi);
    const double k = 0.5 * slurry.density * slurry.drag_coefficient * depth;
    load.drag_x = k * in.i0;
    load.torque = torque_sign * k * in.i1;
  }
  load.lift_y = kSaffman * slurry.viscosity * radius * radius * v_c * factors.lift_factor;
  return load;
}

}  // namespace kerf
