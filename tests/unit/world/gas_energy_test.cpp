// An elastic, frictionless gas of polygons: what is conserved and what is not.
//
// 40 regular 5- to 8-gons (circumdiameter 10-15 um, random orientation, speeds 0.5-1.5 m/s in
// random directions, random spins up to 1 m/s at the rim) in a box periodic in x between two
// fixed walls in y; restitution 1 (no normal dashpot, and then no tangential one either) and
// friction 0 for grains and walls (frictionless_sic()), so no force dissipates.
//
// Run length: 2000 collision times (t_c from time_step_choice(), the stiffest flat-face pair),
// 1e5 steps at t_c/50. A vertex contact is far softer and lasts 30-50 t_c, and the grains start
// ~1 um apart, so 100 t_c would hold only a couple of contacts; 2000 hold about 80.
//
// What each test checks:
// - Total energy K + stored against its initial value: it is not conserved to the engine's
//   bound 1e-4, and not because of the integrator. The contact law does work itself
//   (AreaLawCollisions below): the normal force k_n A0/(a_i+a_j) along the chord normal is not
//   conservative when each polygon has a vertex inside the other (the overlap is a
//   quadrilateral), and that work does not depend on dt.
// - The integrator's part of the drift, E(t) at t_c/50 against the same run at t_c/100 (the
//   law's work is the same in both; the trajectories stay close): under 1e-4.
// - The ledger's balance (relative_residual), which books the law's work as released at the
//   end of each contact.
// - Momentum along x, to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::frictionless_sic;
using testing::grain;
using testing::PortableRandom;
using testing::rect;
using testing::regular;
using testing::wall;

constexpr int kGrains = 40;
constexpr double kCollisionTimes = 2000.0;  // see the header
constexpr int kSampleEvery = 10;            // steps at t_c/50 between samples

struct GasScene {
  std::vector<BodySpec> bodies;
  double length = 0.0;  // of the periodic window, m
};

GasScene gas_scene() {
  constexpr int kColumns = 10, kRows = 4;
  constexpr double kMaxRadius = 7.5e-6, kGap = 1e-6;
  const double cell = 2.0 * kMaxRadius + kGap;
  GasScene s;
  s.length = kColumns * cell;
  const double height = kRows * cell;
  PortableRandom random(12345);
  for (int row = 0; row < kRows; ++row) {
    for (int column = 0; column < kColumns; ++column) {
      const int sides = random.integer(5, 8);
      const double d = random.uniform(10e-6, 15e-6);
      const double r = 0.5 * d;
      // Each circumcircle stays inside its own cell: no two grains overlap, none the walls.
      const double slack = 0.5 * cell - r - 0.1e-6;
      const Vec2 center{(column + 0.5) * cell + random.uniform(-slack, slack),
                        (row + 0.5) * cell + random.uniform(-slack, slack)};
      const double orientation = random.uniform(0.0, 2.0 * std::numbers::pi);
      const double direction = random.uniform(0.0, 2.0 * std::numbers::pi);
      const double speed = random.uniform(0.5, 1.5);
      const double spin = random.uniform(-1.0, 1.0) / r;
      s.bodies.push_back(grain("grain " + std::to_string(s.bodies.size()),
                               regular(sides, r, center, orientation), d,
                               {speed * std::cos(direction), speed * std::sin(direction)}, spin,
                               &frictionless_sic()));
    }
  }
  // Walls twice the window long: the nearest image of a wall covers every grain.
  s.bodies.push_back(wall("floor", rect({-0.5 * s.length, -2 * kMaxRadius}, {1.5 * s.length, 0.0}),
                          12.8e-6, &frictionless_sic()));
  s.bodies.push_back(wall("ceiling", rect({-0.5 * s.length, height}, {1.5 * s.length, height + 2 * kMaxRadius}),
                          12.8e-6, &frictionless_sic()));
  return s;
}

struct GasRun {
  std::vector<double> energy;    // (K + stored) / E0 - 1 at the samples
  std::vector<double> residual;  // energy().relative_residual() at the samples
  double max_momentum_change = 0.0;  // max |P_x - P_x(0)| / sum m |v_x(0)|
  double released = 0.0;             // released_at_contact_end / E0 at the end
  int contacts_begun = 0;
};

double total_energy(const World& w) {
  const EnergyLedger e = w.energy();
  return e.kinetic + e.stored_normal + e.stored_tangential;
}

// One run per (integrator, steps per collision), shared by the tests below.
const GasRun& gas_run(IntegratorKind integrator, int steps_per_collision) {
  static std::map<std::pair<IntegratorKind, int>, GasRun> cache;
  const auto key = std::make_pair(integrator, steps_per_collision);
  if (auto it = cache.find(key); it != cache.end()) return it->second;

  const GasScene scene = gas_scene();
  WorldOptions o;
  o.integrator = integrator;
  o.window = {0.0, scene.length};
  o.contact.normal_restitution = 1.0;
  o.steps_per_collision = steps_per_collision;
  World w(scene.bodies, o);

  auto momentum_x = [&w] {
    double p = 0.0;
    for (int i = 0; i < kGrains; ++i) p += w.mass(i) * w.velocity(i).x;
    return p;
  };
  double momentum_scale = 0.0;
  for (int i = 0; i < kGrains; ++i) momentum_scale += w.mass(i) * std::abs(w.velocity(i).x);
  const double p0 = momentum_x();
  const double e0 = total_energy(w);
  const int sample_every = kSampleEvery * steps_per_collision / 50;
  const double t_end = kCollisionTimes * w.time_step_choice().contact_time;

  GasRun run;
  std::set<std::pair<int, int>> live;
  while (w.time() < t_end) {
    w.step();
    std::set<std::pair<int, int>> now;
    for (const ContactReport& c : w.contacts()) {
      now.insert({c.i, c.j});
      if (!live.count({c.i, c.j})) ++run.contacts_begun;
    }
    live = std::move(now);
    if (w.steps() % sample_every != 0) continue;
    run.energy.push_back(total_energy(w) / e0 - 1.0);
    run.residual.push_back(w.energy().relative_residual());
    run.max_momentum_change = std::max(run.max_momentum_change, std::abs(momentum_x() - p0) / momentum_scale);
  }
  run.released = w.energy().released_at_contact_end / e0;
  return cache[key] = run;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

std::string name_of(const ::testing::TestParamInfo<IntegratorKind>& param_info) {
  return std::string(integrator_name(param_info.param));
}

class GasEnergyTest : public ::testing::TestWithParam<IntegratorKind> {};

// The engine's bound, 1e-4 on the total energy drift, holds for the integrator but not for the
// paper's contact law: the law itself does work in quadrilateral overlaps (header, and
// AreaLawCollisions), 1.45e-3 of E0 in this gas at any dt. So the total drift is asserted to
// be that work plus at most 1e-4 of integration error, and the work to be what the ledger
// books as released at contact ends.
TEST_P(GasEnergyTest, TotalEnergyDriftIsTheLawsWorkPlusLessThan1e4) {
  const GasRun& run = gas_run(GetParam(), 50);
  ASSERT_GT(run.contacts_begun, 50) << "the gas must collide for the test to mean anything";
  EXPECT_LT(max_abs(run.energy), 1e-4 + std::abs(run.released))
      << "max |E/E0 - 1| over " << run.energy.size() << " samples, " << run.contacts_begun
      << " contacts; energy released by the area law at contact ends: " << run.released << " E0";
  // The final drift is the released work, to the integrator's accuracy.
  EXPECT_NEAR(run.energy.back(), -run.released, 1e-4);
}

// The integrator's share of the drift: the same gas at half the step. The work of the law is a
// property of the trajectory, not of dt, so it cancels; what is left is the integration error
// (plus the slow divergence of the two trajectories), which must meet the 1e-4 bound.
TEST_P(GasEnergyTest, IntegrationErrorOfTheEnergyStaysBelow1e4) {
  const GasRun& coarse = gas_run(GetParam(), 50);
  const GasRun& fine = gas_run(GetParam(), 100);
  ASSERT_EQ(coarse.energy.size(), fine.energy.size());
  double worst = 0.0;
  for (size_t k = 0; k < coarse.energy.size(); ++k) {
    worst = std::max(worst, std::abs(coarse.energy[k] - fine.energy[k]));
  }
  EXPECT_LT(worst, 1e-4);
  // And the law's work is indeed the same at both steps (to 1%: it is dt-independent).
  EXPECT_NEAR(coarse.released, fine.released, 0.01 * std::abs(fine.released) + 1e-6);
}

// The ledger: energy in = energy now + energy released or lost. With the law's work booked as
// released when a contact ends, the residual is the integration error alone: < 1e-4.
TEST_P(GasEnergyTest, LedgerBalances) {
  EXPECT_LT(max_abs(gas_run(GetParam(), 50).residual), 1e-4);
}

// Momentum along x. Pair forces act equal and opposite on both bodies, so they cancel in the
// sum exactly except for rounding. A fixed wall could take x-momentum, but only through the
// x-component of its contact force: with friction 0 that force is along the contact normal, and
// for a grain poking through the wall's top face both boundary crossings lie on that exactly
// horizontal edge, so the normal is vertical up to the rounding of the crossing points (~1e-16
// of a chord). The bound 1e-12 of sum m |v_x| leaves room for that rounding over 1e5 steps; a
// normal tilted by 1e-8 rad, or a tangential force left on, would break it.
TEST_P(GasEnergyTest, MomentumAlongThePeriodicAxisIsConserved) {
  EXPECT_LT(gas_run(GetParam(), 50).max_momentum_change, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, GasEnergyTest,
                         ::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                         name_of);

// ---- single collisions: where the area law is conservative and where it is not ------------

struct Collision {
  double kinetic_change;  // K_after / K_before - 1
  double released;        // released_at_contact_end / K_before
};

Collision collide(std::vector<BodySpec> bodies, int steps_per_collision) {
  WorldOptions o;
  o.integrator = IntegratorKind::kVelocityVerlet;
  o.contact.normal_restitution = 1.0;
  o.steps_per_collision = steps_per_collision;
  World w(std::move(bodies), o);
  const double k0 = w.energy().kinetic;
  bool touched = false;
  while (w.steps() < 10'000'000) {
    w.step();
    const bool touching = !w.contacts().empty();
    touched = touched || touching;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_TRUE(w.contacts().empty());
  return {w.energy().kinetic / k0 - 1.0, w.energy().released_at_contact_end / k0};
}

// A vertex into a flat edge: the overlap is a triangle with apex depth delta and base angles
// a1, a2, area A = delta^2 (cot a1 + cot a2) / 2. U = (k_n/L) delta^3 (cot a1 + cot a2) / 6
// is a potential for the law: dU/ddelta = k_n A / L is the normal force, and the angles'
// dependence on the body's turn gives dU/dphi = the torque of that force at the triangle's
// centroid (d(cot a1 + cot a2)/dphi = cot^2 a2 - cot^2 a1 brings in exactly the centroid's
// offset delta (cot a2 - cot a1) / 3 from the apex). So such an impact conserves K to the
// integrator's accuracy (measured 9e-10 at t_c/50), even for a turning body, and the work
// tally returns to ~0 (measured 1e-7: the trapezoid rule in time at the contact's ends).
TEST(AreaLawCollisions, VertexOnEdgeImpactIsConservative) {
  const double d = 12.8e-6, r = 0.5 * d;
  for (double tilt : {0.1, 0.3}) {
    SCOPED_TRACE("tilt " + std::to_string(tilt));
    BodySpec g = grain("pentagon", regular(5, r, {0.0, r + 0.05e-6}, tilt - 0.5 * std::numbers::pi),
                       d, {0.2, -1.0}, 0.0, &frictionless_sic());
    BodySpec w = wall("floor", rect({-5 * d, -d}, {5 * d, 0.0}), d, &frictionless_sic());
    const Collision c = collide({g, w}, 50);
    EXPECT_LT(std::abs(c.kinetic_change), 1e-6);
    EXPECT_LT(std::abs(c.released), 1e-5);
  }
}

// Two equal squares turned by 30 degrees, head-on at +-1 m/s with a 2 um offset: a vertex of each
// enters the other and the overlap is a quadrilateral. Then area A and chord c (the distance
// between the boundary crossings) change independently under a relative translation x, and
// the law's work F.dx = (k_n / L)(A / c) dA is not an exact differential:
// d[(A/c) dA] = -(A/c^2) dc ^ dA != 0. Such a collision does work even when integrated exactly:
// kinetic energy changes by an amount that does not go to 0 with dt (measured -1.4872e-3 at
// t_c/200, -1.4853e-3 at t_c/800; -1.53e-3 at t_c/50 with its integration error), and the
// ledger books it as released at the contact's end. This documents a property of the paper's
// law (docs/model.md section 2), not an integration error; it is what limits energy conservation
// in the gas above.
TEST(AreaLawCollisions, QuadrilateralOverlapDoesWorkIndependentOfDt) {
  const double d = 12.8e-6, r = 0.5 * d;
  const double turn = std::numbers::pi / 6;
  auto bodies = [&] {
    return std::vector<BodySpec>{
        grain("a", regular(4, r, {0.0, 0.0}, turn), d, {1.0, 0.0}, 0.0, &frictionless_sic()),
        grain("b", regular(4, r, {2 * r + 0.1e-6, 2e-6}, turn), d, {-1.0, 0.0}, 0.0,
              &frictionless_sic())};
  };
  const Collision coarse = collide(bodies(), 200);
  const Collision fine = collide(bodies(), 800);
  EXPECT_GT(std::abs(fine.kinetic_change), 1e-4) << "the law did no work";
  EXPECT_NEAR(coarse.kinetic_change, fine.kinetic_change, 0.01 * std::abs(fine.kinetic_change))
      << "the change of K should not depend on dt";
  EXPECT_NEAR(fine.released, -fine.kinetic_change, 0.01 * std::abs(fine.kinetic_change));
}

}  // namespace
}  // namespace kerf
