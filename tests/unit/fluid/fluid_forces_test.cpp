// The slurry's forces on a grain (docs/model.md section 3): drag, Saffman lift and shear torque
// against integrals worked by hand, against a fine quadrature, under symmetries, in the
// relaxation of a free grain to the flow, and on bad input.
#include "physics/fluid/fluid_forces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../geometry/polygon_fixtures.h"

namespace kerf {
namespace {

// docs/model.md section 3, typed in from the document: eta (Table 2), rho_f (PEG-200), c_d.
constexpr double kEta = 0.06;
constexpr double kRhoF = 1120.0;
constexpr double kCd = 1.1;
constexpr double kSaffman = 6.46;

// The reference flow of the hand cases: surface at 0, wire at 40 um moving at 10 m/s, so
// g = 2.5e5 1/s and u(y) = 2.5e5 y.
constexpr CouetteFlow kFlow{0.0, 40e-6, 10.0};
constexpr double kG = 2.5e5;

// 1/2 rho_f c_d d_i: the strip force per unit height per (m/s)^2.
double strip_factor(double depth) { return 0.5 * kRhoF * kCd * depth; }

// Saffman's lift by hand, for a wire moving along +x: 6.46 eta a^2 v_rel sqrt(g / nu_f).
double saffman_lift(double depth, double v_rel_at_centroid, double g) {
  const double a = depth / 2;
  return kSaffman * kEta * a * a * v_rel_at_centroid * std::sqrt(g / (kEta / kRhoF));
}

std::array<Vec2, 4> square_vertices(Vec2 c, double side) {
  const double h = side / 2;
  return {Vec2{c.x - h, c.y - h}, Vec2{c.x + h, c.y - h}, Vec2{c.x + h, c.y + h},
          Vec2{c.x - h, c.y + h}};
}

// Right triangle with its right angle at `corner`, legs `leg` along +x and +y; centroid at
// corner + (leg/3, leg/3).
std::array<Vec2, 3> triangle_vertices(Vec2 corner, double leg) {
  return {corner, Vec2{corner.x + leg, corner.y}, Vec2{corner.x, corner.y + leg}};
}

void expect_rel(double actual, double expected, double tol, const char* what) {
  EXPECT_NEAR(actual, expected, tol * std::abs(expected)) << what;
}

// ---------------------------------------------------------------------------------------
// (a) Hand-worked cases. With s = y - y_c and v_rel = A + B s (B = g), the same-sign strip
// integrals are polynomials:
//   P(s) = integral (A + B s)^2 ds   = A^2 s + A B s^2 + B^2 s^3 / 3
//   Q(s) = integral s (A + B s)^2 ds = A^2 s^2 / 2 + 2 A B s^3 / 3 + B^2 s^4 / 4
// and v|v| = +v^2 where v > 0, -v^2 where v < 0.
double P(double A, double B, double s) { return A * A * s + A * B * s * s + B * B * s * s * s / 3; }
double Q(double A, double B, double s) {
  return A * A * s * s / 2 + 2 * A * B * s * s * s / 3 + B * B * s * s * s * s / 4;
}

constexpr double kHandTol = 1e-12;

TEST(FluidHand, SquareSlowerThanTheFlowEverywhere) {
  // Square of side L = 10 um centred at mid-gap (y_c = 20 um, u = 5 m/s), moving at 2 m/s:
  // A = 3 m/s, B = 2.5e5 1/s over s in [-5, 5] um, v_rel from 1.75 to 4.25 m/s (> 0).
  const double L = 10e-6, A = 3.0, B = kG;
  const Vec2 c{123e-6, 20e-6};
  const auto v = square_vertices(c, L);
  const FluidLoad f = fluid_forces(v, c, {2.0, -0.4}, L, kFlow, SlurryProperties{});
  const double k = strip_factor(L);
  // Symmetric interval: the odd powers drop out.
  //   drag   = k (A^2 L + B^2 L^3 / 12)
  //   torque = -k integral s v^2 = -k (2 A B) L^3 / 12 = -k A B L^3 / 6
  const double drag = k * (A * A * L + B * B * L * L * L / 12);
  const double torque = -k * A * B * L * L * L / 6;
  expect_rel(f.drag_x, drag, kHandTol, "drag");
  expect_rel(f.torque, torque, kHandTol, "torque");
  expect_rel(f.lift_y, saffman_lift(L, A, kG), kHandTol, "lift");
  // The numbers: k = 6.16e-3 kg/m^2, drag = k (9e-5 + 5.2083e-6) m^3/s^2 = 5.8648e-7 N.
  EXPECT_NEAR(f.drag_x, 5.8648e-7, 0.0001e-7);
  EXPECT_LT(f.torque, 0.0);  // more push above the centroid: clockwise
  EXPECT_GT(f.lift_y, 0.0);  // the fluid leads: toward the wire
  std::printf("square, v_rel > 0: drag %.6e N, lift %.6e N, torque %.6e N m\n", f.drag_x,
              f.lift_y, f.torque);
}

TEST(FluidHand, SquareWhoseSlipChangesSignInside) {
  // The same square moving at 5.5 m/s: A = -0.5 m/s, v_rel = -0.5 + 2.5e5 s, zero at
  // s_r = 2 um, from v_lo = -1.75 m/s at the bottom to v_hi = 0.75 m/s at the top.
  const double L = 10e-6, A = -0.5, B = kG, s_r = 2e-6;
  const Vec2 c{-77e-6, 20e-6};
  const auto v = square_vertices(c, L);
  const FluidLoad f = fluid_forces(v, c, {5.5, 0.0}, L, kFlow, SlurryProperties{});
  const double k = strip_factor(L);
  //   integral v|v| = -[P(s_r) - P(-L/2)] + [P(L/2) - P(s_r)]
  const double i0 = -(P(A, B, s_r) - P(A, B, -L / 2)) + (P(A, B, L / 2) - P(A, B, s_r));
  const double i1 = -(Q(A, B, s_r) - Q(A, B, -L / 2)) + (Q(A, B, L / 2) - Q(A, B, s_r));
  // Also by the antiderivative |v|^3 / (3B): (0.75^3 - 1.75^3) / 7.5e5 = -6.58333e-6.
  EXPECT_NEAR(i0, (0.421875 - 5.359375) / 7.5e5, 1e-12 * 6.6e-6);
  expect_rel(f.drag_x, k * i0, kHandTol, "drag");
  expect_rel(f.torque, -k * i1, kHandTol, "torque");
  expect_rel(f.lift_y, saffman_lift(L, A, kG), kHandTol, "lift");
  EXPECT_LT(f.drag_x, 0.0);  // the grain leads over most of its height: braked
  EXPECT_LT(f.lift_y, 0.0);  // the grain leads at its centroid: away from the wire
  EXPECT_LT(f.torque, 0.0);  // still clockwise: v|v| grows with height
  std::printf("square, v_rel changes sign: drag %.6e N, lift %.6e N, torque %.6e N m\n",
              f.drag_x, f.lift_y, f.torque);
}

TEST(FluidHand, TriangleSlowerThanTheFlowEverywhere) {
  // Right triangle, legs 12 um, right angle at (50, 10) um: centroid y_c = 14 um
  // (u = 3.5 m/s), extent s in [-4, 8] um (not centred). Moving at 1 m/s: A = 2.5 m/s,
  // v_rel from 1.5 to 4.5 m/s.
  const double L = 12e-6, A = 2.5, B = kG;
  const Vec2 corner{50e-6, 10e-6};
  const Vec2 c{corner.x + L / 3, corner.y + L / 3};
  const auto v = triangle_vertices(corner, L);
  const FluidLoad f = fluid_forces(v, c, {1.0, 0.0}, L, kFlow, SlurryProperties{});
  const double k = strip_factor(L);
  const double lo = -L / 3, hi = 2 * L / 3;
  expect_rel(f.drag_x, k * (P(A, B, hi) - P(A, B, lo)), kHandTol, "drag");
  expect_rel(f.torque, -k * (Q(A, B, hi) - Q(A, B, lo)), kHandTol, "torque");
  expect_rel(f.lift_y, saffman_lift(L, A, kG), kHandTol, "lift");
  std::printf("triangle, v_rel > 0: drag %.6e N, lift %.6e N, torque %.6e N m\n", f.drag_x,
              f.lift_y, f.torque);
}

TEST(FluidHand, TriangleWhoseSlipChangesSignInside) {
  // The same triangle moving at 3.8 m/s: A = -0.3 m/s, zero at s_r = 1.2 um, v_rel from
  // -1.3 m/s (bottom) to 1.7 m/s (top).
  const double L = 12e-6, A = -0.3, B = kG, s_r = 1.2e-6;
  const Vec2 corner{50e-6, 10e-6};
  const Vec2 c{corner.x + L / 3, corner.y + L / 3};
  const auto v = triangle_vertices(corner, L);
  const FluidLoad f = fluid_forces(v, c, {3.8, 0.0}, L, kFlow, SlurryProperties{});
  const double k = strip_factor(L);
  const double lo = -L / 3, hi = 2 * L / 3;
  const double i0 = -(P(A, B, s_r) - P(A, B, lo)) + (P(A, B, hi) - P(A, B, s_r));
  const double i1 = -(Q(A, B, s_r) - Q(A, B, lo)) + (Q(A, B, hi) - Q(A, B, s_r));
  // By |v|^3 / (3B): (1.7^3 - 1.3^3) / 7.5e5 = 2.716e-6.
  EXPECT_NEAR(i0, (4.913 - 2.197) / 7.5e5, 1e-12 * 2.8e-6);
  expect_rel(f.drag_x, k * i0, kHandTol, "drag");
  expect_rel(f.torque, -k * i1, kHandTol, "torque");
  expect_rel(f.lift_y, saffman_lift(L, A, kG), kHandTol, "lift");
  EXPECT_GT(f.drag_x, 0.0);  // the fluid leads over most of the height
  EXPECT_LT(f.lift_y, 0.0);  // but the grain leads at the centroid
  std::printf("triangle, v_rel changes sign: drag %.6e N, lift %.6e N, torque %.6e N m\n",
              f.drag_x, f.lift_y, f.torque);
}

TEST(FluidHand, ProjectedHeightIsTheVertexExtent) {
  // A square of side L turned by 45 degrees spans L sqrt(2) in y: in fluid at rest
  // (wire_speed 0) the drag is -1/2 rho c_d d h_i v|v| with h_i = L sqrt(2).
  const double L = 10e-6, vx = 0.7;
  const Vec2 c{0.0, 15e-6};
  const double r = L / std::sqrt(2.0);
  const std::array<Vec2, 4> diamond{Vec2{c.x, c.y - r}, Vec2{c.x + r, c.y}, Vec2{c.x, c.y + r},
                                    Vec2{c.x - r, c.y}};
  const CouetteFlow still{0.0, 40e-6, 0.0};
  const FluidLoad f = fluid_forces(diamond, c, {vx, 0.0}, L, still, SlurryProperties{});
  expect_rel(f.drag_x, -strip_factor(L) * (2 * r) * vx * vx, kHandTol, "drag");
  EXPECT_EQ(f.lift_y, 0.0);
  EXPECT_NEAR(f.torque, 0.0, 1e-14 * std::abs(f.drag_x) * L);
}

TEST(FluidHand, PowerIsForceTimesVelocityPlusTorqueTimesSpin) {
  const double L = 10e-6;
  const Vec2 c{0.0, 20e-6};
  const auto v = square_vertices(c, L);
  const Vec2 vel{2.0, -0.4};
  const FluidLoad f = fluid_forces(v, c, vel, L, kFlow, SlurryProperties{});
  const double omega = -3.0e4;
  EXPECT_DOUBLE_EQ(fluid_power(f, vel, omega),
                   f.drag_x * 2.0 + f.lift_y * -0.4 + f.torque * omega);
  EXPECT_EQ(fluid_power(f, {0.0, 0.0}, 0.0), 0.0);
}

TEST(FluidHand, DefaultsAreTheModelsValues) {
  const SlurryProperties p;
  EXPECT_EQ(p.viscosity, kEta);
  EXPECT_EQ(p.density, kRhoF);
  EXPECT_EQ(p.drag_coefficient, kCd);
  EXPECT_DOUBLE_EQ(p.kinematic_viscosity(), kEta / kRhoF);
  EXPECT_NO_THROW(validate_slurry_properties(p));
  EXPECT_EQ(kFlow.gap(), 40e-6);
  EXPECT_DOUBLE_EQ(kFlow.shear_rate(), kG);
  EXPECT_DOUBLE_EQ(kFlow.u(20e-6), 5.0);
  EXPECT_EQ(kFlow.u(0.0), 0.0);
  EXPECT_DOUBLE_EQ(kFlow.u(40e-6), 10.0);
}

TEST(FluidHand, LiteralTorqueSignOptionFlipsOnlyTheTorque) {
  const double L = 10e-6;
  const Vec2 c{0.0, 20e-6};
  const auto v = square_vertices(c, L);
  const FluidLoad right = fluid_forces(v, c, {2.0, 0.0}, L, kFlow, SlurryProperties{});
  const FluidLoad literal = fluid_forces(v, c, {2.0, 0.0}, L, kFlow, SlurryProperties{},
                                         {ShearTorqueSign::kLiteralReading});
  EXPECT_EQ(literal.torque, -right.torque);
  EXPECT_EQ(literal.drag_x, right.drag_x);
  EXPECT_EQ(literal.lift_y, right.lift_y);
}

// ---------------------------------------------------------------------------------------
// (b) The closed forms against composite Simpson with 1e5 intervals, written here.
template <class F>
double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double odd = 0.0, even = 0.0;
  for (int i = 1; i < n; ++i) (i % 2 ? odd : even) += f(a + i * h);
  return h / 3 * (f(a) + 4 * odd + 2 * even + f(b));
}

TEST(FluidQuadrature, ClosedFormsMatchSimpsonOnRandomGrains) {
  std::mt19937_64 rng(20130077);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  constexpr int kIntervals = 100000;
  double worst_drag = 0, worst_torque = 0, worst_drag_scaled = 0, worst_torque_scaled = 0;
  int sign_changes = 0;
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const double size = 2e-6 + 30e-6 * u01(rng);
    CouetteFlow flow;
    flow.y_surface = -1e-4 + 2e-4 * u01(rng);
    flow.y_wire = flow.y_surface + size * (1.0 + 9.0 * u01(rng));
    flow.wire_speed = (u01(rng) < 0.5 ? -1.0 : 1.0) * (1.0 + 49.0 * u01(rng));
    const double y_center = flow.y_surface + (flow.y_wire - flow.y_surface) * u01(rng);
    const ConvexPolygon poly =
        testing::random_convex_polygon(rng, {-2.5e-4 + 5e-4 * u01(rng), y_center}, size / 2);
    const Vec2 c = centroid(poly.vertices());
    double y_lo = c.y, y_hi = c.y;
    for (const Vec2 p : poly) y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);

    const double h = flow.y_wire - flow.y_surface, U = flow.wire_speed;
    const double u_c = U * (c.y - flow.y_surface) / h;
    // Half the trials slip in both directions over the grain's height.
    const double spread = std::abs(U) / h * (y_hi - y_lo);
    const double vx = trial % 2 ? u_c + spread * (u01(rng) - 0.5)
                                : u_c + 2.0 * std::abs(U) * (u01(rng) - 0.5);
    const Vec2 vel{vx, 3.0 * (u01(rng) - 0.5)};
    const SlurryProperties slurry{0.01 + 0.2 * u01(rng), 900.0 + 500.0 * u01(rng),
                                  0.5 + 1.5 * u01(rng)};
    const double depth = size;

    const double k = 0.5 * slurry.density * slurry.drag_coefficient * depth;
    auto v_rel = [&](double y) { return U * (y - flow.y_surface) / h - vx; };
    auto dF = [&](double y) { return k * v_rel(y) * std::abs(v_rel(y)); };
    auto dM = [&](double y) { return -(y - c.y) * dF(y); };
    const double drag = simpson(dF, y_lo, y_hi, kIntervals);
    const double torque = simpson(dM, y_lo, y_hi, kIntervals);
    // The scale a cancelling result is measured against: the integrals of |integrand|.
    auto abs_dF = [&](double y) { return std::abs(dF(y)); };
    auto abs_dM = [&](double y) { return std::abs(dM(y)); };
    const double drag_scale = simpson(abs_dF, y_lo, y_hi, kIntervals);
    const double torque_scale = simpson(abs_dM, y_lo, y_hi, kIntervals);
    if (v_rel(y_lo) * v_rel(y_hi) < 0) ++sign_changes;

    const FluidLoad f = fluid_forces(poly, c, vel, depth, flow, slurry);
    const double e_drag = std::abs(f.drag_x - drag), e_torque = std::abs(f.torque - torque);
    worst_drag_scaled = std::max(worst_drag_scaled, e_drag / drag_scale);
    worst_torque_scaled = std::max(worst_torque_scaled, e_torque / torque_scale);
    EXPECT_LE(e_drag, 1e-10 * drag_scale);
    EXPECT_LE(e_torque, 1e-10 * torque_scale);
    // Relative to the value itself, wherever the value is not a near cancellation.
    if (std::abs(drag) > 1e-3 * drag_scale) {
      worst_drag = std::max(worst_drag, e_drag / std::abs(drag));
      EXPECT_LE(e_drag, 1e-10 * std::abs(drag));
    }
    if (std::abs(torque) > 1e-3 * torque_scale) {
      worst_torque = std::max(worst_torque, e_torque / std::abs(torque));
      EXPECT_LE(e_torque, 1e-10 * std::abs(torque));
    }

    const double g = U / h, nu = slurry.viscosity / slurry.density, a = depth / 2;
    // Lift: sign(g) 6.46 eta a^2 v_rel(y_c) sqrt(|g| / nu_f). v_rel(y_c) may be a small
    // difference of u_c and vx, so the tolerance also scales with |u_c| + |vx|.
    const double lift_per_slip = 6.46 * slurry.viscosity * a * a * std::sqrt(std::abs(g) / nu);
    const double lift = std::copysign(1.0, g) * lift_per_slip * (u_c - vx);
    EXPECT_NEAR(f.lift_y, lift,
                1e-12 * std::abs(lift) + 1e-14 * lift_per_slip * (std::abs(u_c) + std::abs(vx)));
  }
  EXPECT_GE(sign_changes, 80);
  std::printf("200 grains (%d with a sign change inside): worst |closed - Simpson| relative "
              "to the value: drag %.2e, torque %.2e; to the integral of |integrand|: drag "
              "%.2e, torque %.2e\n",
              sign_changes, worst_drag, worst_torque, worst_drag_scaled, worst_torque_scaled);
}

// ---------------------------------------------------------------------------------------
// (c) Symmetries.
TEST(FluidSymmetry, FluidAtRestIsPlainQuadraticDrag) {
  // wire_speed 0: uniform slip -vx, so drag = -1/2 rho c_d d h_i vx|vx|, no lift, and a
  // torque only from the centroid's offset in its extent.
  const CouetteFlow still{0.0, 40e-6, 0.0};
  const double L = 12e-6;
  for (const double vx : {0.7, -2.5, 0.0}) {
    SCOPED_TRACE(vx);
    const Vec2 c{3e-6, 18e-6};
    const FluidLoad sq =
        fluid_forces(square_vertices(c, L), c, {vx, 0.1}, L, still, SlurryProperties{});
    const double k = strip_factor(L);
    EXPECT_NEAR(sq.drag_x, -k * L * vx * std::abs(vx), kHandTol * k * L * vx * vx);
    EXPECT_EQ(sq.lift_y, 0.0);
    EXPECT_NEAR(sq.torque, 0.0, 1e-14 * k * L * L * vx * vx);

    // Triangle: s in [-L/3, 2L/3], torque = -k (-vx|vx|) ((2L/3)^2 - (L/3)^2) / 2.
    const Vec2 corner{0.0, 10e-6};
    const Vec2 tc{L / 3, corner.y + L / 3};
    const FluidLoad tr =
        fluid_forces(triangle_vertices(corner, L), tc, {vx, 0.0}, L, still, SlurryProperties{});
    EXPECT_NEAR(tr.drag_x, -k * L * vx * std::abs(vx), kHandTol * k * L * vx * vx);
    EXPECT_EQ(tr.lift_y, 0.0);
    EXPECT_NEAR(tr.torque, k * vx * std::abs(vx) * L * L / 6, kHandTol * k * L * L * vx * vx);
  }
}

TEST(FluidSymmetry, GrainMovingWithTheFlowAtItsCentroid) {
  // Uniform region (fluid at rest, grain at rest): nothing at all.
  const double L = 12e-6;
  const Vec2 c{0.0, 20e-6};
  const auto sq = square_vertices(c, L);
  const FluidLoad none = fluid_forces(sq, c, {0.0, 0.0}, L, {0.0, 40e-6, 0.0}, SlurryProperties{});
  EXPECT_EQ(none.drag_x, 0.0);
  EXPECT_EQ(none.lift_y, 0.0);
  EXPECT_EQ(none.torque, 0.0);
  // In shear, moving with the fluid at the centroid: v_rel = g s is odd, so no net drag and
  // no lift, but a clockwise torque -k g|g| integral s^2|s| ds = -k g^2 L^4 / 32.
  const double u_c = 10.0 * (20e-6 - 0.0) / 40e-6;
  const FluidLoad f = fluid_forces(sq, c, {u_c, 0.0}, L, kFlow, SlurryProperties{});
  const double k = strip_factor(L);
  const double torque = -k * kG * kG * L * L * L * L / 32;
  EXPECT_NEAR(f.drag_x, 0.0, 1e-13 * k * kG * kG * L * L * L);
  EXPECT_EQ(f.lift_y, 0.0);
  expect_rel(f.torque, torque, kHandTol, "torque");
  std::printf("square moving with the flow at mid-gap: torque %.6e N m (clockwise)\n", f.torque);
}

TEST(FluidSymmetry, ReversingWireAndGrainFlipsDragAndTorqueNotLift) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE(trial);
    const CouetteFlow flow{0.0, 50e-6, 1.0 + 30.0 * u01(rng)};
    const ConvexPolygon poly =
        testing::random_convex_polygon(rng, {0.0, 10e-6 + 30e-6 * u01(rng)}, 6e-6);
    const Vec2 c = centroid(poly.vertices());
    const Vec2 vel{flow.wire_speed * (u01(rng) - 0.2), u01(rng) - 0.5};
    const FluidLoad f = fluid_forces(poly, c, vel, 12e-6, flow, SlurryProperties{});
    const CouetteFlow reversed{flow.y_surface, flow.y_wire, -flow.wire_speed};
    const FluidLoad r = fluid_forces(poly, c, {-vel.x, vel.y}, 12e-6, reversed, SlurryProperties{});
    EXPECT_EQ(r.drag_x, -f.drag_x);
    EXPECT_EQ(r.torque, -f.torque);
    EXPECT_EQ(r.lift_y, f.lift_y);  // Saffman's lift is mirror-symmetric (see the header)

    // Mirroring the grain in x, or moving it along x, changes nothing: only heights matter.
    std::vector<Vec2> mirrored;
    for (int i = poly.size() - 1; i >= 0; --i) mirrored.push_back({1e-4 - poly[i].x, poly[i].y});
    const FluidLoad m =
        fluid_forces(mirrored, {1e-4 - c.x, c.y}, vel, 12e-6, flow, SlurryProperties{});
    EXPECT_EQ(m.drag_x, f.drag_x);
    EXPECT_EQ(m.lift_y, f.lift_y);
    EXPECT_EQ(m.torque, f.torque);

    // Moving everything up by 1 mm: the same forces to rounding of the shifted coordinates.
    const double dy = 1e-3;
    const CouetteFlow up{flow.y_surface + dy, flow.y_wire + dy, flow.wire_speed};
    const ConvexPolygon shifted = poly.translated({0.0, dy});
    const FluidLoad s =
        fluid_forces(shifted, centroid(shifted.vertices()), vel, 12e-6, up, SlurryProperties{});
    const double scale = strip_factor(12e-6) * 12e-6 * flow.wire_speed * flow.wire_speed;
    EXPECT_NEAR(s.drag_x, f.drag_x, 1e-9 * scale);
    EXPECT_NEAR(s.torque, f.torque, 1e-9 * scale * 12e-6);
    EXPECT_NEAR(s.lift_y, f.lift_y, 1e-9 * std::abs(f.lift_y) + 1e-20);
  }
}

// ---------------------------------------------------------------------------------------
// (d) A free grain relaxing to the flow: m dv/dt = F_drag(v) by explicit RK4.
struct Relaxation {
  double final_velocity = 0.0;
  double late_decay_rate = 0.0;  // -d ln|u_c - v| / dt late in the approach, 1/s
  bool monotone = true;
  bool overshoot = false;
};

Relaxation relax(double v_start, double u_c, double t_end, double dt) {
  const double L = 12.8e-6;
  const Vec2 c{0.0, 20e-6};  // mid-gap of kFlow
  const auto sq = square_vertices(c, L);
  const double mass = 3210.0 * L * L * L;  // SiC, a prism of depth d_i = L
  auto accel = [&](double v) {
    return fluid_forces(sq, c, {v, 0.0}, L, kFlow, SlurryProperties{}).drag_x / mass;
  };
  Relaxation r;
  double v = v_start, t = 0.0;
  const double direction = u_c > v_start ? 1.0 : -1.0;
  double t1 = -1, e1 = 0, t2 = -1, e2 = 0;
  while (t < t_end) {
    const double k1 = accel(v), k2 = accel(v + 0.5 * dt * k1), k3 = accel(v + 0.5 * dt * k2),
                 k4 = accel(v + dt * k3);
    const double next = v + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (direction * (next - v) < 0) r.monotone = false;
    if (direction * (next - u_c) > 0) r.overshoot = true;
    v = next;
    t += dt;
    const double e = std::abs(u_c - v) / u_c;
    if (t1 < 0 && e < 1e-4) t1 = t, e1 = e;
    if (t2 < 0 && e < 1e-8) t2 = t, e2 = e;
  }
  r.final_velocity = v;
  if (t1 > 0 && t2 > t1) r.late_decay_rate = std::log(e1 / e2) / (t2 - t1);
  return r;
}

TEST(FluidRelaxation, FreeGrainReachesTheFlowSpeedAtItsHeight) {
  // Square of side 12.8 um at mid-gap: u(y_c) = wire_speed / 2 = 5 m/s. Near the end the
  // slip changes sign inside the grain and the drag is linear in the slip:
  // F = k (6 c^2 w + 2 w^3) / (3 g), c = g L/2, w = u_c - v, so the late approach is
  // exponential with rate k g L^2 / (2 m) (the shear makes it so; in fluid at rest quadratic
  // drag would only give an algebraic 1/t approach).
  const double L = 12.8e-6, u_c = 5.0;
  const double mass = 3210.0 * L * L * L;
  const double rate = strip_factor(L) * kG * L * L / (2 * mass);
  const double tau = 1 / rate;
  for (const double v_start : {0.0, 10.0}) {  // from rest, and from the wire's speed
    SCOPED_TRACE(v_start);
    const Relaxation r = relax(v_start, u_c, 40 * tau, tau / 400);
    EXPECT_TRUE(r.monotone);
    EXPECT_FALSE(r.overshoot);
    EXPECT_NEAR(r.final_velocity, u_c, 1e-6 * u_c);
    EXPECT_NEAR(r.late_decay_rate, rate, 1e-3 * rate);
    std::printf("relaxation from %.1f m/s: tau = %.4e s, after 40 tau v = %.15f m/s "
                "(|v - u_c|/u_c = %.2e), late decay rate %.6e 1/s vs %.6e predicted\n",
                v_start, tau, r.final_velocity, std::abs(r.final_velocity - u_c) / u_c,
                r.late_decay_rate, rate);
  }
}

// ---------------------------------------------------------------------------------------
// (e) Bad input: a clear message naming the field, its value and the allowed range.
std::string message_of(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

TEST(FluidBadInput, SlurryPropertiesOutOfRange) {
  SlurryProperties p;
  p.viscosity = -0.06;
  std::string m = message_of([&] { validate_slurry_properties(p); });
  expect_contains(m, "viscosity = -0.06 Pa s");
  expect_contains(m, "allowed (0, inf) Pa s");
  p = {};
  p.density = 0.0;
  expect_contains(message_of([&] { validate_slurry_properties(p); }), "density = 0 kg/m^3");
  p = {};
  p.drag_coefficient = std::numeric_limits<double>::quiet_NaN();
  expect_contains(message_of([&] { validate_slurry_properties(p); }),
                  "drag_coefficient = nan is out of range");
  // fluid_forces refuses them too, with the same message.
  p = {};
  p.viscosity = -0.06;
  const Vec2 c{0.0, 20e-6};
  const auto sq = square_vertices(c, 10e-6);
  m = message_of([&] { fluid_forces(sq, c, {1.0, 0.0}, 10e-6, kFlow, p); });
  expect_contains(m, "viscosity = -0.06 Pa s");
}

TEST(FluidBadInput, GapMustBePositive) {
  const Vec2 c{0.0, 20e-6};
  const auto sq = square_vertices(c, 10e-6);
  for (const double y_wire : {0.0, -5e-6}) {
    SCOPED_TRACE(y_wire);
    const CouetteFlow bad{0.0, y_wire, 10.0};
    const std::string m = message_of([&] { validate_couette_flow(bad); });
    expect_contains(m, "gap h = y_wire - y_surface = ");
    expect_contains(m, "allowed (0, inf) m");
    const SlurryProperties p;
    EXPECT_EQ(message_of([&] { fluid_forces(sq, c, {1.0, 0.0}, 10e-6, bad, p); }), m);
  }
  const CouetteFlow nan_speed{0.0, 40e-6, std::numeric_limits<double>::quiet_NaN()};
  expect_contains(message_of([&] { validate_couette_flow(nan_speed); }), "wire_speed = nan m/s");
  EXPECT_NO_THROW(validate_couette_flow(kFlow));
}

TEST(FluidBadInput, GrainInputMustBeFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec2 c{0.0, 20e-6};
  const auto sq = square_vertices(c, 10e-6);
  const SlurryProperties p;
  std::string m = message_of([&] { fluid_forces(sq, c, {nan, 0.0}, 10e-6, kFlow, p); });
  expect_contains(m, "grain velocity = (nan, 0) m/s is not finite");
  m = message_of([&] { fluid_forces(sq, c, {1.0, INFINITY}, 10e-6, kFlow, p); });
  expect_contains(m, "grain velocity = (1, inf) m/s is not finite");
  expect_contains(message_of([&] { fluid_forces(sq, c, {1.0, 0.0}, 0.0, kFlow, p); }),
                  "depth d_i = 0 m is out of range");
  expect_contains(message_of([&] { fluid_forces(sq, {0.0, nan}, {1.0, 0.0}, 1e-5, kFlow, p); }),
                  "centroid = (0, nan) m is not finite");
  auto holed = sq;
  holed[2].y = nan;
  expect_contains(message_of([&] { fluid_forces(holed, c, {1.0, 0.0}, 1e-5, kFlow, p); }),
                  "vertex y-coordinate is not finite");
  const std::array<Vec2, 3> flat{Vec2{0, 1e-5}, Vec2{1e-5, 1e-5}, Vec2{2e-5, 1e-5}};
  expect_contains(message_of([&] { fluid_forces(flat, c, {1.0, 0.0}, 1e-5, kFlow, p); }),
                  "projected height y_hi - y_lo = 0 m is out of range");
}

}  // namespace
}  // namespace kerf
