// The grain's event rule in a running world with fracture (docs/model.md section 4.2): a grain
// loaded slowly through F_crit against a flat surface and unloaded again fires exactly one
// event (model 2's contact rule fires a chain, as the contacts with the reshaped pieces begin
// anew above F_crit), and a grain dragged along the surface at a constant load above F_crit
// chips about once per fragment length 2 lc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "physics/fracture/fracture_module.h"
#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::rect;

constexpr double kCritical = 0.03;  // F_crit of silicon, N
constexpr double kSize = 12.8e-6;   // grain depth and width, m
constexpr int kSlots = 256;         // surface pieces: one block and spare slots for the cuts

const Material& si() { return builtin_material("Si"); }

// Steel without friction: a wedge that loads the grain without dragging it along.
const Material& frictionless_steel() {
  static const Material m = [] {
    Material s = builtin_material("steel");
    s.name = "steel (frictionless)";
    s.friction = 0.0;
    return s;
  }();
  return m;
}

// The surface, a wide silicon block (slot 0, top at y = 0), and its spare slots.
std::vector<BodySpec> surface() {
  std::vector<BodySpec> b;
  BodySpec block = testing::wall("surface", rect({-150e-6, -30e-6}, {150e-6, 0.0}), kSize, &si());
  block.contact_length_rule = ContactLengthRule::kPartner;
  b.push_back(block);
  for (int k = 1; k < kSlots; ++k) {
    BodySpec spare = block;
    spare.name = "spare " + std::to_string(k);
    spare.active = false;
    b.push_back(spare);
  }
  return b;
}

struct FractureWorld {
  std::unique_ptr<World> world;
  FractureModule* fracture = nullptr;
};

FractureWorld make(std::vector<BodySpec> bodies, const std::string& rule, SurfaceLaw law) {
  FractureSettings settings;
  settings.indentation = indentation_parameters_for(si());
  settings.events = event_rule_parameters_for(settings.indentation);
  settings.scope = rule == "grain" ? EventScope::kGrain : EventScope::kContact;
  std::vector<std::unique_ptr<StepObserver>> observers;
  auto module = std::make_unique<FractureModule>(settings, 0, kSlots, PeriodicWindow{});
  FractureWorld r;
  r.fracture = module.get();
  observers.push_back(std::move(module));
  WorldOptions o;
  o.contact.surface_law = law;
  r.world = std::make_unique<World>(std::move(bodies), o, std::vector<std::unique_ptr<ForceModule>>{},
                                    std::move(observers));
  return r;
}

// ---- a slow load cycle ------------------------------------------------------------------
//
// A triangle standing on its flat base, apex up, under a frictionless steel wedge whose shallow
// V bottom (faces at 5 degrees, apex down) passes along x at 2 m/s: the grain's apex meets the
// V's descending face, its apex, then its rising face, so the interference at the grain's apex
// rises at s v = 0.17 m/s to I0 and falls again. Nearly all of it is taken by the soft top
// contact (the area law at the grain's apex, F ~ K tan(theta) I^2), so the load peaks at
// about K tan(theta) I0^2, chosen at 3 F_crit, far below the hardness at the base.
constexpr double kApexHeight = 8e-6;
constexpr double kWedgeSpeed = 2.0;
const double kSlope = std::tan(5.0 * std::numbers::pi / 180.0);

struct SlowCycle {
  double interference = 0.0;  // I0, m
  double cycle_time = 0.0;    // s

  std::vector<BodySpec> bodies() const {
    std::vector<BodySpec> b = surface();
    const Vec2 tri[] = {{-kSize / 2, 0.0}, {kSize / 2, 0.0}, {0.0, kApexHeight}};
    b.push_back(grain("grain", ConvexPolygon::trusted(tri), kSize));
    const double half = 60e-6, apex_y = kApexHeight - interference;
    const double start_x = -(interference / kSlope + 2e-6);  // the V's apex, left of the grain's
    const Vec2 v[] = {{start_x, apex_y},
                      {start_x + half, apex_y + kSlope * half},
                      {start_x + half, apex_y + kSlope * half + 20e-6},
                      {start_x - half, apex_y + kSlope * half + 20e-6},
                      {start_x - half, apex_y + kSlope * half}};
    BodySpec wedge;
    wedge.name = "wedge";
    wedge.kind = BodyKind::kPrescribed;
    wedge.material = &frictionless_steel();
    wedge.depth = kSize;
    wedge.contact_length_rule = ContactLengthRule::kPartner;
    wedge.velocity = {kWedgeSpeed, 0.0};
    wedge.shape = ConvexPolygon::trusted(v);
    b.push_back(wedge);
    return b;
  }

  static SlowCycle peaking_at(double force) {
    SlowCycle c;
    c.interference = 1e-6;  // a first guess, to ask the world for the pair's constants
    const World probe(c.bodies(), WorldOptions{});
    const int g = kSlots, w = kSlots + 1;
    const PairParameters p = probe.pair_parameters(g, w);
    const double tan_half_apex = (kSize / 2) / kApexHeight;
    c.interference = std::sqrt(force * p.contact_length_sum / (p.normal_stiffness * tan_half_apex));
    c.cycle_time = 2.0 * (c.interference / kSlope + 2e-6) / kWedgeSpeed;
    return c;
  }
};

struct CycleOutcome {
  size_t events = 0;
  double peak_load = 0.0;
};

CycleOutcome run_cycle(const std::string& rule, SurfaceLaw law) {
  const SlowCycle c = SlowCycle::peaking_at(3.0 * kCritical);
  FractureWorld r = make(c.bodies(), rule, law);
  while (r.world->time() < c.cycle_time) r.world->step();
  return {r.fracture->events().size(), r.fracture->peak_normal_force()};
}

TEST(GrainEvents, SlowLoadCycleFiresExactlyOnce) {
  for (SurfaceLaw law : {SurfaceLaw::kPlastic, SurfaceLaw::kArea}) {
    SCOPED_TRACE(law == SurfaceLaw::kPlastic ? "plastic" : "area");
    const CycleOutcome o = run_cycle("grain", law);
    EXPECT_GT(o.peak_load, 1.5 * kCritical);
    EXPECT_LT(o.peak_load, 4.0 * kCritical);
    EXPECT_EQ(o.events, 1u);
  }
}

// The same cycle under model 2's rule: each piece the cut leaves under the base is a new
// contact, loaded above F_crit on the falling load, and fires again.
TEST(GrainEvents, ContactRuleFiresAChainOnTheSameCycle) {
  const CycleOutcome o = run_cycle("rising_peaks", SurfaceLaw::kPlastic);
  EXPECT_GE(o.events, 2u);
}

// ---- a grain dragged at a constant load ------------------------------------------------------
//
// A flat grain (40 x 6 um, its long face down, 12.8 um deep) under a steel plate pressed down
// by 1.5 F_crit and dragged along x at 1 m/s: the plate's friction (0.7) holds the grain, which
// slides on the silicon (0.5). After the first event, at the load's first peak, the grain is
// spent while it stays loaded; it chips again each time it has slid one fragment length. The
// chips, 2 lc long and contiguous, dig a trench under the grain's middle; its long face rests
// on the surface on both sides of it for the first eight of them, which are what is measured.
TEST(GrainEvents, DraggedGrainChipsOncePerFragmentLength) {
  const double load = 1.5 * kCritical, speed = 1.0, width = 40e-6;
  std::vector<BodySpec> b = surface();
  b.push_back(grain("grain", rect({-width / 2, 0.0}, {width / 2, 6e-6}), kSize));
  BodySpec plate = testing::pressed_wall("plate", rect({-80e-6, 6e-6}, {80e-6, 26e-6}), kSize, -load, speed);
  plate.contact_length_rule = ContactLengthRule::kPartner;
  // As light as the grain, so that the contacts' dashpots (sized on the pair's reduced mass)
  // damp the plate's bounce too: the load on the grain settles to the plate's.
  plate.load_mass = 1e-11;
  b.push_back(plate);
  FractureWorld r = make(b, "grain", SurfaceLaw::kPlastic);
  const double span = 2.0 * lateral_crack_length(load, indentation_parameters_for(si()));
  const size_t chips = 8;
  while (r.world->time() < 2.0 * chips * span / speed && r.fracture->events().size() < chips) r.world->step();
  const std::vector<RemovalEvent>& events = r.fracture->events();
  ASSERT_EQ(events.size(), chips);
  // The first spacing follows the first, overshooting peak; the rest, the constant load.
  double mean = 0.0;
  for (size_t k = 2; k < chips; ++k) {
    const double spacing = events[k].x - events[k - 1].x;
    EXPECT_GT(spacing, 0.5 * span) << "event " << k;
    mean += spacing / static_cast<double>(chips - 2);
  }
  EXPECT_NEAR(mean, span, 0.25 * span);
  // Re-armed by sliding, each fires at the load it has then (the plate's, once its landing has
  // rung out).
  for (size_t k = 2; k < chips; ++k) {
    EXPECT_NEAR(events[k].normal_force, load, 0.1 * load) << "event " << k;
  }
}

}  // namespace
}  // namespace kerf
