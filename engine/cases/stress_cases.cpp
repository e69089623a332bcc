#include "cases/stress_cases.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <numbers>
#include <random>

#include "cases/impacts.h"
#include "cases/shear_cell.h"

namespace kerf {

namespace {

const Material* stiffer(const Material& base, double factor) {
  // Materials outlive the cases: kept here for the life of the program.
  static std::vector<std::unique_ptr<Material>> kept;
  Material m = base;
  m.name = base.name + " x" + std::to_string(static_cast<int>(factor));
  m.youngs_modulus *= factor;
  kept.push_back(std::make_unique<Material>(m));
  return kept.back().get();
}

BodySpec free_body(std::string name, ConvexPolygon shape, double size, Vec2 velocity, double spin) {
  BodySpec b;
  b.name = std::move(name);
  b.kind = BodyKind::kFree;
  b.shape = shape;
  b.material = &builtin_material("SiC");
  b.depth = size;
  b.stiffness_size = size;
  b.velocity = velocity;
  b.angular_velocity = spin;
  return b;
}

BodySpec fixed_wall(std::string name, ConvexPolygon shape, double depth) {
  BodySpec b;
  b.name = std::move(name);
  b.kind = BodyKind::kFixed;
  b.shape = shape;
  b.material = &builtin_material("steel");
  b.depth = depth;
  return b;
}

// A box periodic in x with a floor and a ceiling, for free bodies to fly about in.
void add_floor_and_ceiling(StressCase& c, double length, double height, double depth) {
  c.options.window = {0.0, length};
  c.bodies.push_back(fixed_wall("floor", rectangle({-length, -depth}, {2 * length, 0.0}), depth));
  c.bodies.push_back(fixed_wall("ceiling", rectangle({-length, height}, {2 * length, height + depth}), depth));
}

StressCase stiff_shear_cell() {
  ShearCellSpec spec;
  spec.grains = 40;
  const ShearCell cell = make_shear_cell(spec);
  StressCase c{"stiffness x1000", "40-grain shear cell, every Young's modulus x1000",
               cell.bodies, cell.options, 3000, false};
  const Material* sic = stiffer(builtin_material("SiC"), 1000);
  const Material* steel = stiffer(builtin_material("steel"), 1000);
  for (BodySpec& b : c.bodies) b.material = b.kind == BodyKind::kFree ? sic : steel;
  return c;
}

// Bodies start 20 nm apart and closing at ~1 m/s, so that every case has its contacts
// within the first few thousand steps.
constexpr double kGap = 20e-9;

StressCase tiny_among_large() {
  StressCase c{"1 um among 30 um", "6 grains of 1 um falling onto 6 of 30 um (mass ratio ~27000)", {}, {}, 6000, false};
  const double big = 30e-6, small = 1e-6;
  const double length = 8 * big, height = 4 * big;
  add_floor_and_ceiling(c, length, height, big);
  for (int k = 0; k < 6; ++k) {
    // A large square just above the floor, a small grain just above it, both closing.
    const double x = (k + 0.5) * length / 6;
    const double top = kGap + big;
    c.bodies.push_back(free_body("large " + std::to_string(k), rectangle({x - big / 2, kGap}, {x + big / 2, top}), big,
                                 {0.0, -0.5}, 0.0));
    const ConvexPolygon grain = regular_polygon(5, 0.5 * small, {x + 0.1 * big * (k - 2.5), 0.0}, 0.1 * k);
    double lowest = 1e300;
    for (Vec2 v : grain) lowest = std::min(lowest, v.y);
    c.bodies.push_back(free_body("small " + std::to_string(k), grain.translated({0.0, top + kGap - lowest}), small,
                                 {0.0, -1.0}, 0.0));
  }
  return c;
}

StressCase fast_corner_impact() {
  ImpactSpec spec;
  spec.speed = 50.0;
  spec.corner_first = true;
  const ImpactCase i = make_impact(spec);
  return {"impact at 50 m/s", "a square corner-first onto a wall at 50 m/s", i.bodies, i.options, 3000, false};
}

StressCase slender_rods() {
  StressCase c{"slender (aspect 10)", "10 rods 20 x 2 um, spinning into each other", {}, {}, 6000, false};
  const double rod = 20e-6, width = 2e-6;
  const double length = 6 * rod, height = 4 * rod;
  add_floor_and_ceiling(c, length, height, rod);
  for (int k = 0; k < 5; ++k) {
    // Pairs of crossed rods whose tips are kGap apart, spinning and closing.
    const double x = (k + 0.5) * length / 5;
    const ConvexPolygon flat = rectangle({x - rod / 2, height / 2 - width}, {x + rod / 2, height / 2});
    const ConvexPolygon upright = rectangle({x - width / 2, height / 2 + kGap}, {x + width / 2, height / 2 + kGap + rod});
    c.bodies.push_back(free_body("rod " + std::to_string(2 * k), flat, width, {0.0, 0.5}, 1e4 * (k - 2)));
    c.bodies.push_back(free_body("rod " + std::to_string(2 * k + 1), upright, width, {0.0, -0.5}, -2e4 * (k - 2)));
  }
  return c;
}

StressCase deep_initial_overlap() {
  const double d = 12.8e-6;
  StressCase c{"deep initial overlap", "two grains placed half inside each other", {}, {}, 100, true};
  c.bodies.push_back(free_body("grain A", regular_polygon(6, d / 2, {0.0, 0.0}, 0.0), d, {}, 0.0));
  c.bodies.push_back(free_body("grain B", regular_polygon(6, d / 2, {0.4 * d, 0.0}, 0.3), d, {}, 0.0));
  return c;
}

StressCase crowd_at_the_seam() {
  StressCase c{"many at the seam", "a column of 12 grains on the periodic seam, falling onto the floor", {}, {}, 6000, false};
  const double d = 12.8e-6;
  const double length = 10 * d, height = 14 * d;
  add_floor_and_ceiling(c, length, height, d);
  double y = kGap;
  for (int k = 0; k < 12; ++k) {
    // Squares alternately just left and just right of the seam (x = 0), kGap apart.
    const double x = (k % 2 == 0 ? -0.3 : 0.3) * d;
    c.bodies.push_back(free_body("seam grain " + std::to_string(k), rectangle({x - d / 2, y}, {x + d / 2, y + d}), d,
                                 {0.0, -1.0 - 0.1 * k}, 0.0));
    y += d + kGap;
  }
  return c;
}

// A square pressed onto a wall by a constant load, undamped: a contact that oscillates for
// ever. Velocity Verlet is stable for omega dt < 2 and not above; dt is a fraction of 2/omega.
StressCase pressed_square(double fraction) {
  ImpactSpec spec;
  spec.restitution = 1.0;
  const LinearContact lc = flat_impact_closed_form(spec);
  ImpactCase i = make_impact(spec);
  BodySpec& square = i.bodies[0];
  const double mass = square.material->density * spec.size * spec.size * spec.size;
  const double k_eff = lc.omega * lc.omega * mass;
  const double load = 1e-4;  // N
  // Start at rest, pressed to half the equilibrium depth: it oscillates about the equilibrium.
  const double depth = 0.5 * load / k_eff;
  square.kind = BodyKind::kLoadControlled;
  square.load_axis = Axis::kY;
  square.load = -load;
  square.velocity = {};
  square.shape = square.shape.translated({0.0, -spec.initial_gap - depth});
  const bool above = fraction > 1.0;
  StressCase c{above ? "dt above the limit" : "dt below the limit",
               std::string("square pressed on a wall, undamped, dt = ") + (above ? "1.1" : "0.9") +
                   " x 2/omega (Verlet's limit)",
               i.bodies, i.options, 2000, above};
  c.options.integrator = IntegratorKind::kVelocityVerlet;
  c.options.time_step = fraction * 2.0 / lc.omega;
  return c;
}

}  // namespace

std::vector<StressCase> make_stress_cases() {
  return {stiff_shear_cell(),     tiny_among_large(),        fast_corner_impact(),
          slender_rods(),         deep_initial_overlap(),    crowd_at_the_seam(),
          pressed_square(1.1), pressed_square(0.9)};
}

StressOutcome run_stress_case(const StressCase& c) {
  StressOutcome out;
  const auto start = std::chrono::steady_clock::now();
  try {
    World w(c.bodies, c.options);
    out.dt = w.dt();
    for (long long n = 0; n < c.steps; ++n) w.step();
    out.steps = w.steps();
    out.relative_residual = w.energy().relative_residual();
    out.max_overlap_fraction = w.max_overlap_fraction();
  } catch (const SimulationError& e) {
    out.stopped = true;
    out.quantity = e.quantity();
    out.message = e.what();
    out.stable_dt = e.stable_dt();
    out.steps = e.step();
    out.dt = e.dt();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace kerf
