// Impacts whose outcome is known in closed form (docs/model.md sections 2.2-2.4), run through
// the world: a 90 degree corner into a flat face under the area law without damping (depth,
// contact time, peak force) and under the plastic law (indentation depth, peak load
// v sqrt(2 H D m), dissipated work), and the realised restitution of flat faces and corners
// with the dashpot sized on the contact's own stiffness: the nominal one at every speed.
#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double kSize = 12.8e-6;  // square side and depth, m

const Material& si() { return builtin_material("Si"); }

// A SiC square falling at `speed` onto a wide fixed block, corner first (turned by 45 degrees,
// exactly symmetric about x = 0, so nothing turns) or flat, from a gap of 1 nm.
std::vector<BodySpec> falling_square(double speed, bool corner, const Material* block) {
  const double r = kSize / std::sqrt(2.0);
  ConvexPolygon shape;
  if (corner) {
    const double yc = r + 1e-9;
    const Vec2 v[] = {{0.0, yc - r}, {r, yc}, {0.0, yc + r}, {-r, yc}};
    shape = ConvexPolygon::trusted(v);
  } else {
    shape = rect({-kSize / 2, 1e-9}, {kSize / 2, kSize + 1e-9});
  }
  BodySpec square = grain("square", shape, kSize, {0.0, -speed});
  BodySpec w = wall("block", rect({-5 * kSize, -2 * kSize}, {5 * kSize, 0.0}), kSize, block);
  w.contact_length = r;  // the square's a_i (its centroid-to-vertex distance), so a_i + a_j = 2 r
  return {square, w};
}

struct Outcome {
  double restitution = 0.0;
  double contact_time = 0.0;
  double max_depth = 0.0;   // of the square's lowest point below the block's top
  double peak_force = 0.0;  // normal
  EnergyLedger energy;
};

// Steps at t_c / steps_per_contact (t_c from `contact_time`) until the contact has ended.
Outcome run(std::vector<BodySpec> bodies, WorldOptions o, double contact_time, double steps_per_contact) {
  o.time_step = contact_time / steps_per_contact;
  World w(std::move(bodies), o);
  const double speed = -w.velocity(0).y;
  Outcome out;
  double t_start = -1.0;
  while (w.time() < 20.0 * contact_time) {
    w.step();
    const std::vector<ContactReport> c = w.contacts();
    const double lowest = w.polygon(0)[0].y;
    double bottom = lowest;
    for (Vec2 v : w.polygon(0)) bottom = std::min(bottom, v.y);
    out.max_depth = std::max(out.max_depth, -bottom);
    if (!c.empty()) {
      out.peak_force = std::max(out.peak_force, c[0].normal_force);
      if (t_start < 0) t_start = w.time() - 0.5 * w.dt();
    } else if (t_start >= 0) {
      out.contact_time = w.time() - 0.5 * w.dt() - t_start;
      break;
    }
  }
  EXPECT_GE(t_start, 0.0) << "no contact";
  EXPECT_GT(out.contact_time, 0.0) << "the contact did not end";
  out.restitution = w.velocity(0).y / speed;
  out.energy = w.energy();
  return out;
}

// The undamped quadratic spring m x'' = -K x^2 (the area law at a 90 degree corner, A0 = x^2,
// K = k_n / (a_i + a_j)): depth (3 m v^2 / (2 K))^(1/3), peak force K x_max^2, contact time
// 2 (x_max / v) integral_0^1 du / sqrt(1 - u^3) = 2 (x_max / v) Gamma(4/3) Gamma(1/2) / Gamma(5/6).
TEST(ImpactClosedForm, AreaLawCornerWithoutDamping) {
  for (double speed : {0.5, 2.0, 8.0}) {
    SCOPED_TRACE("speed " + std::to_string(speed));
    WorldOptions o;
    o.contact.normal_restitution = 1.0;
    const std::vector<BodySpec> bodies = falling_square(speed, true, &testing::steel());
    const World probe(bodies, o);
    const PairParameters p = probe.pair_parameters(0, 1);
    const double m = probe.mass(0);
    const double K = p.normal_stiffness / p.contact_length_sum;
    const double depth = std::cbrt(1.5 * m * speed * speed / K);
    const double time = 2.0 * depth / speed * std::tgamma(4.0 / 3.0) * std::tgamma(0.5) / std::tgamma(5.0 / 6.0);
    const Outcome r = run(bodies, o, time, 400);
    EXPECT_NEAR(r.max_depth, depth, 0.01 * depth);
    EXPECT_NEAR(r.peak_force, K * depth * depth, 0.01 * K * depth * depth);
    EXPECT_NEAR(r.contact_time, time, 0.01 * time);
    EXPECT_NEAR(r.restitution, 1.0, 0.01);
  }
}

// The plastic law at a 90 degree corner (chord 2 x): F = 2 H D x while loading, so the work
// H D x^2 takes the impact's 1/2 m v^2 at depth x = v sqrt(m / (2 H D)) and peak load
// P = v sqrt(2 H D m), independent of any stiffness; unloading at E* D gives back P^2 / (2 E* D),
// and the rest is the plastic work the ledger books. Without a dashpot (restitution 1) the
// rebound speed is P / sqrt(m E* D), a restitution sqrt(2 H D / E* D) = 0.47 at every speed.
TEST(ImpactClosedForm, PlasticLawCorner) {
  for (double speed : {0.5, 2.0, 8.0}) {
    SCOPED_TRACE("speed " + std::to_string(speed));
    WorldOptions o;
    o.contact.normal_restitution = 1.0;
    const std::vector<BodySpec> bodies = falling_square(speed, true, &si());
    const World probe(bodies, o);
    const PairParameters p = probe.pair_parameters(0, 1);
    ASSERT_EQ(p.law, NormalLaw::kPlastic);
    const double m = probe.mass(0);
    const double hd = si().vickers_hardness * kSize;
    EXPECT_DOUBLE_EQ(p.yield_force_per_chord, hd);
    const double depth = speed * std::sqrt(m / (2.0 * hd));
    const double peak = speed * std::sqrt(2.0 * hd * m);
    const double k_e = p.elastic_stiffness;
    const double dissipated = 0.5 * m * speed * speed - peak * peak / (2.0 * k_e);
    const double rebound = peak / std::sqrt(m * k_e);
    // The loading lasts a quarter period of the spring 2 H D, the unloading a quarter of k_e;
    // then the square leaves its dent, as deep as the permanent depth, at the rebound speed.
    const double permanent = depth - peak / k_e;
    const double time =
        0.5 * std::numbers::pi * (std::sqrt(m / (2.0 * hd)) + std::sqrt(m / k_e)) + permanent / rebound;
    const Outcome r = run(bodies, o, time, 400);
    EXPECT_NEAR(r.max_depth, depth, 0.01 * depth);
    EXPECT_NEAR(r.peak_force, peak, 0.01 * peak);
    EXPECT_NEAR(r.energy.plastic, dissipated, 0.01 * dissipated);
    EXPECT_NEAR(r.restitution, rebound / speed, 0.01 * rebound / speed);
    EXPECT_NEAR(r.contact_time, time, 0.01 * time);
    // The ledger balances: what came in is kinetic energy now plus the plastic work.
    EXPECT_LT(std::abs(r.energy.relative_residual()), 1e-3);
  }
}

// The dashpot sized on the contact's own stiffness with the damping ratio of its shape: a flat
// face (a linear spring) and a corner (a quadratic one) rebound with the nominal restitution,
// clamped as the engine runs them, at every speed (the contact has no scale of its own), and
// so does the plastic law's flat face, whose elastic branch it damps.
TEST(ImpactClosedForm, RealisedRestitutionIsTheNominalOne) {
  for (double nominal : {0.5, 0.8}) {
    for (double speed : {0.5, 2.0, 8.0}) {
      for (bool corner : {false, true}) {
        for (const Material* block : {&testing::steel(), &si()}) {
          if (corner && block == &si()) continue;  // the plastic corner: its own test above
          SCOPED_TRACE(::testing::Message() << "e " << nominal << " speed " << speed
                                            << (corner ? " corner" : " flat") << " on " << block->name);
          WorldOptions o;
          o.contact.normal_restitution = nominal;
          const std::vector<BodySpec> bodies = falling_square(speed, corner, block);
          const World probe(bodies, o);
          // Steps per contact from the engine's own estimate (of the flat face, the stiffest).
          const double t_c = probe.time_step_choice().contact_time;
          const double time = corner ? 30.0 * t_c : t_c;  // the corner is far softer
          const Outcome r = run(bodies, o, time, corner ? 4000 : 200);
          EXPECT_NEAR(r.restitution, nominal, 0.02 * nominal);
        }
      }
    }
  }
}

// Model 2's dashpot, fixed on k_n, does not: a corner at 1 m/s is nearly critically damped.
TEST(ImpactClosedForm, NormalStiffnessDampingOverDampsCorners) {
  WorldOptions o;
  o.contact.normal_restitution = 0.5;
  o.contact.damping_sizing = DampingSizing::kNormalStiffness;
  const std::vector<BodySpec> bodies = falling_square(1.0, true, &testing::steel());
  const World probe(bodies, o);
  const Outcome r = run(bodies, o, 30.0 * probe.time_step_choice().contact_time, 4000);
  EXPECT_LT(r.restitution, 0.25);
}

}  // namespace
}  // namespace kerf
