// Corner-first impact: a square turned by 45 degrees falls on a flat fixed wall.
//
// The overlap is a right isosceles triangle of depth delta and area A0 = delta^2, so the normal
// law of docs/model.md section 2 becomes a quadratic spring plus the linear dashpot,
//
//   m delta'' = -(K delta^2 + b delta'),   K = k_n / (a_i + a_j),  b = b_n,
//
// clamped at zero (no pull). The force acts at the triangle's centroid, straight below the
// square's centroid, so nothing turns. In the units delta* = (m v^2 / K)^(1/3) (v the impact
// speed) and tau = delta* / v this is
//
//   x'' = -max(0, x^2 + beta x'),   x(0) = 0, x'(0) = 1,   beta = b tau / m = b delta* / (m v),
//
// so the restitution e = -x'(end) depends on beta alone, and beta ~ v^(-1/3).
//
// Why e must rise with speed. Without damping the energy x'^2/2 + x^3/3 = 1/2 is conserved; to
// first order in beta the dashpot removes beta * integral of x'^2 ds = 2 beta * integral from 0
// to x_max of sqrt(1 - 2x^3/3) dx = 2 beta x_max I_half, with x_max = (3/2)^(1/3) and
// I_half = integral_0^1 sqrt(1 - u^3) du = Gamma(4/3) Gamma(3/2) / Gamma(11/6) = 0.8413, so
// e^2 = 1 - 4 beta x_max I_half + ..., i.e. de/dbeta = -1.93 < 0: more damping per contact, less
// rebound. A faster impact goes deeper, where the spring is stiffer (dF/ddelta = 2 K delta),
// and is over sooner (t_c ~ v^(-1/3)), so the dashpot acts for a shorter time relative to the
// spring: beta falls as v^(-1/3) and e rises. (A linear spring has no such scale: its e is the
// same at every speed, which is what flat_impact_test checks.)
//
// The clamp (ContactRules.clamp_tensile_normal_force = true, the default) is the physical
// choice and the one used here: K delta^2 vanishes faster than b delta' as delta -> 0, so an
// unclamped dashpot ends every corner contact by pulling the bodies together (glue). Measured
// at 2 m/s with the rules' restitution 0.9: e = 0.31 clamped, 0.08 unclamped. The clamp also
// keeps the force continuous where the contact ends (it reaches zero before delta does),
// leaving only a kink, where the unclamped law jumps from b delta' to 0 and so makes the
// restitution first order in dt with an erratic constant.
//
// These tests take the dashpot fixed on k_n (DampingSizing::kNormalStiffness, model 2's rule):
// a constant b, for which the reduced equation above holds and the integrators' orders can be
// measured on a stiffening contact. It sets b from the rules' restitution for a flat face (the
// linear law). A corner is far softer at these depths (~70x at 1 m/s), so the same b
// over-damps it: with the restitution 0.5 a corner at 1 m/s keeps almost nothing. The tests
// use the rules' restitution 0.9, which leaves corner restitutions between 0.1 and 0.55 over
// 0.25-16 m/s. The default dashpot, sized on the contact's own stiffness, gives a corner the
// nominal restitution at every speed (impact_closed_form_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::rect;
using testing::wall;

// Contact time of the undamped quadratic spring in units of tau:
// 2 x_max integral_0^1 du / sqrt(1 - u^3), the integral = Gamma(4/3) Gamma(1/2) / Gamma(5/6).
double undamped_contact_time_in_tau() {
  const double x_max = std::cbrt(1.5);
  const double integral = std::tgamma(4.0 / 3.0) * std::tgamma(0.5) / std::tgamma(5.0 / 6.0);
  return 2.0 * x_max * integral;
}

// The reduced equation above, clamped, solved independently of the engine (classical RK4 with
// a step far below the engine's). Starts at x0 >= 0 with x' = 1; returns -x' when x returns to 0.
double reference_restitution(double beta, double x0) {
  auto accel = [beta](double x, double u) { return -std::max(0.0, x * x + beta * u); };
  const double h = 2e-5;
  double x = x0, u = 1.0;
  while (true) {
    const double k1x = u, k1u = accel(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const double x_next = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double u_next = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (x_next <= 0.0) return -u_next;  // after the clamp engages the motion is free: u is final
    x = x_next;
    u = u_next;
  }
}

struct CornerImpact {
  double d = 12.8e-6;             // side and depth of the square, m
  double speed = 1.0;             // impact speed, m/s
  double rules_restitution = 0.9; // ContactRules.normal_restitution (sets b_n, see above)
  // Initial penetration in units of delta*: 0 starts at the first touch; > 0 starts inside the
  // contact so that the force at t = 0 is already the contact's (see the convergence tests).
  double start_depth = 0.0;

  double circumradius() const { return d / std::sqrt(2.0); }

  std::vector<BodySpec> bodies(double vertex_height) const {
    const double r = circumradius();
    const double yc = r + vertex_height;
    // Exactly symmetric about x = 0, so that the overlap centroid lies below the centroid.
    const Vec2 v[] = {{0.0, yc - r}, {r, yc}, {0.0, yc + r}, {-r, yc}};
    BodySpec g = grain("diamond", ConvexPolygon::trusted(v), d, {0.0, -speed});
    BodySpec w = wall("wall", rect({-5 * d, -2 * d}, {5 * d, 0.0}), d);
    w.contact_length = r;  // the square's a_i (= r), so a_i + a_j = 2 r
    return {g, w};
  }
  WorldOptions options(IntegratorKind integrator, double dt) const {
    WorldOptions o;
    o.integrator = integrator;
    o.time_step = dt;
    o.contact.normal_restitution = rules_restitution;
    o.contact.clamp_tensile_normal_force = true;
    o.contact.damping_sizing = DampingSizing::kNormalStiffness;  // a constant b (see the header)
    return o;
  }

  struct Scales {
    double delta_star, tau, beta;
  };
  Scales scales() const {
    World probe(bodies(1e-9), options(IntegratorKind::kVelocityVerlet, 1e-12));
    const PairParameters p = probe.pair_parameters(0, 1);
    const double m = probe.mass(0);
    const double k = p.normal_stiffness / p.contact_length_sum;
    const double delta_star = std::cbrt(m * speed * speed / k);
    return {delta_star, delta_star / speed, p.normal_damping * delta_star / (m * speed)};
  }
  double contact_time() const { return undamped_contact_time_in_tau() * scales().tau; }

  struct Result {
    double restitution;
    double spin_speed;  // |omega| r / v: should be ~0 by symmetry
  };
  Result run(IntegratorKind integrator, double steps_per_contact) const {
    const Scales s = scales();
    const double tc = undamped_contact_time_in_tau() * s.tau;
    World w(bodies(-start_depth * s.delta_star), options(integrator, tc / steps_per_contact));
    bool touched = false;
    while (w.time() < 5.0 * tc) {
      w.step();
      const bool touching = !w.contacts().empty();
      touched = touched || touching;
      if (touched && !touching) break;
    }
    EXPECT_TRUE(touched);
    EXPECT_TRUE(w.contacts().empty()) << "the contact did not end within 5 t_c";
    return {w.velocity(0).y / speed, std::abs(w.angular_velocity(0)) * circumradius() / speed};
  }
};

std::string name_of(const ::testing::TestParamInfo<IntegratorKind>& param_info) {
  return std::string(integrator_name(param_info.param));
}

class CornerImpactTest : public ::testing::TestWithParam<IntegratorKind> {};

// (a) The restitution rises with the impact speed, and at every speed it is the solution of the
// reduced equation for that speed's beta.
TEST_P(CornerImpactTest, RestitutionRisesWithImpactSpeed) {
  double previous = 0.0;
  for (double v : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0}) {
    SCOPED_TRACE("impact speed " + std::to_string(v) + " m/s");
    CornerImpact impact;
    impact.speed = v;
    impact.start_depth = 1e-3;  // a primed start (see below); costs ~1e-4 of the rebound
    const CornerImpact::Result r = impact.run(GetParam(), 200);
    // At t_c/200 both integrators are within ~3e-5 of the limit (next test); 1e-3 is a wide
    // margin for that, yet a wrong area law (say A0 = delta^2 / 2) would move beta by 26% and
    // e by several percent.
    const double expected = reference_restitution(impact.scales().beta, impact.start_depth);
    EXPECT_NEAR(r.restitution, expected, 1e-3 * expected) << "beta = " << impact.scales().beta;
    EXPECT_GT(r.restitution, previous) << "the restitution must rise with speed (see the header)";
    EXPECT_LT(r.spin_speed, 1e-6);
    previous = r.restitution;
  }
}

// (b) Convergence in dt. Started inside the contact (x0 = 1e-3), the force at t = 0 is the
// contact's own and is in the integrator's start, and the clamp leaves only a kink where the
// contact ends, so the error against the reduced equation falls as dt^2 for Verlet. The kink's
// error is itself O(dt^2) for Verlet, with a constant that depends on where in a step the kink
// falls: the ratio per halving scatters about 4 (measured 4.5, 4.2, 3.7 at 2 m/s), hence
// [2.5, 6.5].
// Gear from prime() is second order too (gear5.h: the third derivative of a spring force is not
// 0 at t = 0), but its constant is far smaller: it must beat Verlet at every dt and gain at
// least the second-order factor 64 from t_c/25 to t_c/200 (measured: errors 4.6e-4, 5.6e-5,
// 9.1e-6, 5.1e-6 against Verlet's 2.1e-3, 4.6e-4, 1.1e-4, 3.0e-5; Gear's last halving gains
// little because the kink's error, not the start, is then its floor).
TEST(CornerImpactConvergence, RestitutionConvergesAtTheIntegratorsOrder) {
  CornerImpact impact;
  impact.speed = 2.0;
  impact.start_depth = 1e-3;
  const double expected = reference_restitution(impact.scales().beta, impact.start_depth);
  const std::vector<double> steps = {25, 50, 100, 200};
  std::vector<double> verlet_error, gear_error;
  for (double n : steps) {
    verlet_error.push_back(
        std::abs(impact.run(IntegratorKind::kVelocityVerlet, n).restitution - expected));
    gear_error.push_back(std::abs(impact.run(IntegratorKind::kGear5, n).restitution - expected));
  }
  for (size_t k = 0; k + 1 < steps.size(); ++k) {
    SCOPED_TRACE("t_c/" + std::to_string(static_cast<int>(steps[k])) + " -> t_c/" +
                 std::to_string(static_cast<int>(steps[k + 1])));
    const double ratio = verlet_error[k] / verlet_error[k + 1];
    EXPECT_GE(ratio, 2.5) << "Verlet errors " << verlet_error[k] << " -> " << verlet_error[k + 1];
    EXPECT_LE(ratio, 6.5) << "Verlet errors " << verlet_error[k] << " -> " << verlet_error[k + 1];
  }
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_LT(gear_error[k], verlet_error[k]) << "t_c/" << steps[k];
  }
  EXPECT_GE(gear_error.front() / gear_error.back(), 64.0)
      << "Gear errors " << gear_error.front() << " -> " << gear_error.back();
  // The limit itself: the finest Verlet run is within its own O(dt^2) error of the reference.
  EXPECT_LT(verlet_error.back(), 1e-4 * expected);
}

// (b') The physical start, at the first touch, is only first order for both integrators: the
// dashpot makes the force jump from 0 to b v the moment the bodies touch, and a step that
// straddles that moment misses about b v dt / 2 of impulse (Verlet averages the force at both
// ends of the step, and the one at its start is 0). That error is proportional to dt, so each
// halving must halve it (ratio 2 +- 0.3 for the O(dt^2) part above; measured 1.98, 2.01 for
// Verlet and 1.90, 1.97 for Gear, errors 1.0e-2 -> 2.5e-3 from t_c/50 to t_c/200). At the
// automatic step (the flat face's t_c / 50) this 2 m/s corner contact gets ~1000 steps, so the
// shortfall there is ~5e-4 in e = 0.31.
TEST_P(CornerImpactTest, FirstTouchStartIsFirstOrder) {
  CornerImpact impact;
  impact.speed = 2.0;
  impact.start_depth = 0.0;
  const double expected = reference_restitution(impact.scales().beta, 0.0);
  double previous_error = 0.0;
  for (double n : {50.0, 100.0, 200.0}) {
    const double error = std::abs(impact.run(GetParam(), n).restitution - expected);
    if (previous_error > 0.0) {
      EXPECT_NEAR(previous_error / error, 2.0, 0.3) << "t_c/" << n;
    }
    previous_error = error;
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, CornerImpactTest,
                         ::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                         name_of);

}  // namespace
}  // namespace kerf
