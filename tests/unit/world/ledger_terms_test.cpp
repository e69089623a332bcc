// The energy ledger's terms against values computed without it, each in a case where it is
// the term that moves: the fluid's work on a grain the flow carries off from rest is the
// grain's kinetic energy; a constant load's work is the load times its path; the normal dashpot
// takes what a head-on impact loses; friction and the work of a prescribed motion both grow at
// mu F_n v while a held block slides on a fixed one.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "contact/material.h"
#include "physics/fluid/slurry_module.h"
#include "world/world.h"
#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::frictionless_sic;
using testing::grain;
using testing::pressed_wall;
using testing::sic;
using testing::wall;

double kinetic(const World& w, int i) {
  const Vec2 v = w.velocity(i);
  const double spin = w.angular_velocity(i);
  return 0.5 * w.mass(i) * (v.x * v.x + v.y * v.y) + 0.5 * w.moment_of_inertia(i) * spin * spin;
}

// A grain halfway up the slurry gap under a wire moving at 10 m/s, carried at the flow's speed
// at its centre (no drag, no lift) and not yet turning: the shear torque spins it up. No
// contact touches it, so the fluid's work is the kinetic energy it gained, nearly all of it in
// the spin (a ledger without the torque's work would miss it all). The slurry module books
// its work as power times dt at the step's predicted velocity, a first-order rule: the gap to
// the kinetic energy halves with dt (1/steps of the total, 4e-4 at 2500 steps).
struct FluidRun {
  double work = 0.0, gained = 0.0, spin_energy = 0.0, other_terms = 0.0;
};

FluidRun fluid_run(double dt) {
  constexpr double kSize = 12.8e-6, kGap = 60e-6;
  std::vector<BodySpec> bodies;
  bodies.push_back(wall("surface", rectangle({-200e-6, -20e-6}, {200e-6, 0.0}), kSize, &builtin_material("Si")));
  bodies.push_back(grain("grain", rectangle({-kSize / 2, 0.5 * kGap - kSize / 2}, {kSize / 2, 0.5 * kGap + kSize / 2}),
                         kSize, {5.0, 0.0}, 0.0, &builtin_material("SiC")));
  BodySpec wire = wall("wire", rectangle({-200e-6, kGap}, {200e-6, kGap + 20e-6}), kSize);
  wire.kind = BodyKind::kPrescribed;
  wire.velocity = {10.0, 0.0};
  bodies.push_back(wire);
  std::vector<std::unique_ptr<ForceModule>> modules;
  modules.push_back(std::make_unique<SlurryModule>(SlurryProperties{}, FluidModel{}, 2, 10e-6, 0.0));
  WorldOptions o;
  o.time_step = dt;
  World w(std::move(bodies), o, std::move(modules));
  const double before = kinetic(w, 1);
  while (w.time() < 5e-6 - 0.5 * dt) w.step();
  const EnergyLedger e = w.energy();
  return {e.work_fluid, kinetic(w, 1) - before,
          0.5 * w.moment_of_inertia(1) * w.angular_velocity(1) * w.angular_velocity(1),
          e.damping_normal + e.damping_tangential + e.friction + e.plastic + e.work_prescribed + e.work_loads};
}

TEST(LedgerTerms, FluidWorkIsTheKineticEnergyTheFlowGaveToFirstOrderInDt) {
  const FluidRun coarse = fluid_run(2e-9), fine = fluid_run(1e-9);
  ASSERT_GT(fine.spin_energy, 0.5 * fine.gained) << "the spin must carry most of it";
  EXPECT_LT(std::abs(fine.work - fine.gained), 5e-4 * fine.gained);
  const double ratio = (coarse.work - coarse.gained) / (fine.work - fine.gained);
  EXPECT_NEAR(ratio, 2.0, 0.2) << "first order: the gap halves with dt";
  EXPECT_EQ(fine.other_terms, 0.0);
}

// A body under a constant load and nothing else: the load's work is the load times the path
// it made the body go, and all of it is kinetic energy.
TEST(LedgerTerms, LoadWorkIsTheLoadTimesItsPath) {
  constexpr double kLoad = -2e-3;  // N, along +y: downwards
  std::vector<BodySpec> bodies;
  bodies.push_back(pressed_wall("wire", rectangle({0.0, 0.0}, {100e-6, 20e-6}), 10e-6, kLoad, 0.0));
  bodies.push_back(wall("far wall", rectangle({0.0, -1.0}, {100e-6, -0.9}), 10e-6));
  WorldOptions o;
  o.time_step = 1e-8;
  World w(std::move(bodies), o);
  const double y0 = w.position(0).y;
  for (int k = 0; k < 2000; ++k) w.step();
  const double path = w.position(0).y - y0;
  ASSERT_LT(path, 0.0);
  const EnergyLedger e = w.energy();
  EXPECT_NEAR(e.work_loads, kLoad * path, 1e-12 * kLoad * path);  // F dq, exactly
  EXPECT_NEAR(e.work_loads, e.kinetic, 1e-9 * e.work_loads);
}

// A square dropped face first onto a fixed floor, no friction: once it has bounced off, the
// normal dashpot has taken the kinetic energy it lost (the flat face's spring gives back what
// it stored), and nothing else has.
TEST(LedgerTerms, NormalDampingTakesWhatAHeadOnImpactLoses) {
  constexpr double kSize = 10e-6;
  std::vector<BodySpec> bodies;
  bodies.push_back(wall("floor", rectangle({-50e-6, -10e-6}, {50e-6, 0.0}), kSize, &frictionless_sic()));
  bodies.push_back(grain("square", rectangle({-kSize / 2, 0.2e-6}, {kSize / 2, 0.2e-6 + kSize}), kSize, {0.0, -1.0},
                         0.0, &frictionless_sic()));
  World w(std::move(bodies), WorldOptions{});
  const double before = kinetic(w, 1);
  bool touched = false;
  while (w.time() < 1e-5) {
    w.step();
    if (!w.contacts().empty()) touched = true;
    if (touched && w.contacts().empty()) break;
  }
  ASSERT_TRUE(touched && w.contacts().empty()) << "the square must have bounced off";
  ASSERT_GT(w.velocity(1).y, 0.0);
  const EnergyLedger e = w.energy();
  const double lost = before - kinetic(w, 1);
  ASSERT_GT(lost, 0.5 * before) << "restitution 0.5 loses three quarters";
  EXPECT_NEAR(e.damping_normal + e.released_at_contact_end, lost, 1e-3 * lost);
  EXPECT_LT(std::abs(e.released_at_contact_end), 1e-3 * lost);
  EXPECT_EQ(e.friction + e.damping_tangential + e.plastic, 0.0);
}

// A block held at 1 % overlap on a fixed floor and moved along it at a constant speed (a
// prescribed body): once its tangential spring has let go, it slides at |F_t| = mu F_n, and
// friction and the prescribed motion's work both grow at mu F_n v (the spring's energy stays).
TEST(LedgerTerms, FrictionAndPrescribedWorkGrowAtMuTimesTheNormalForceTimesTheSpeed) {
  constexpr double kSize = 10e-6, kSpeed = 0.5;
  std::vector<BodySpec> bodies;
  bodies.push_back(wall("floor", rectangle({-1e-3, -10e-6}, {1e-3, 0.0}), kSize, &sic()));
  BodySpec block = grain("block", rectangle({-kSize / 2, -0.01 * kSize}, {kSize / 2, 0.99 * kSize}), kSize,
                         {kSpeed, 0.0}, 0.0, &sic());
  block.kind = BodyKind::kPrescribed;
  bodies.push_back(block);
  World w(std::move(bodies), WorldOptions{});
  const double mu = w.pair_parameters(0, 1).friction;
  ASSERT_GT(mu, 0.0);
  while (w.time() < 2e-7) w.step();  // the spring lets go within a few ns
  ASSERT_EQ(w.contacts().size(), 1u);
  ASSERT_TRUE(w.contacts()[0].sliding);
  const double normal = w.contacts()[0].normal_force;
  const EnergyLedger a = w.energy();
  const double t0 = w.time();
  while (w.time() < 4e-7) w.step();
  const EnergyLedger b = w.energy();
  const double rate = mu * std::abs(normal) * kSpeed, span = w.time() - t0;
  EXPECT_NEAR((b.friction - a.friction) / span, rate, 1e-6 * rate);
  EXPECT_NEAR((b.work_prescribed - a.work_prescribed) / span, rate, 1e-6 * rate);
  EXPECT_EQ(b.damping_normal, a.damping_normal);  // no normal motion, no normal dashpot
}

}  // namespace
}  // namespace kerf
