// The plastic law of the grain-silicon contact (docs/model.md section 2.4) on real overlaps:
// a 90 degree corner yields at H D chord from first touch, unloads and reloads elastically at
// E* D, and deepens plastically again past its deepest point; a flat face stays elastic; the
// pair rules give the law to pairs with a hardness only.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "contact/contact_law.h"
#include "contact/material.h"
#include "contact/pair_parameters.h"

namespace kerf {
namespace {

constexpr double kDepth = 12.8e-6;  // D, m

const Material& si() { return builtin_material("Si"); }
const Material& sic() { return builtin_material("SiC"); }

// A SiC grain on the Si surface, as the world makes the pair (walls take the grain's size,
// contact length and depth).
PairParameters grain_on_silicon(ContactRules rules = {}) {
  const ContactSide grain{&sic(), kDepth, 6.7e-12, 6.4e-6, kDepth};
  const ContactSide surface{&si(), kDepth, INFINITY, 6.4e-6, kDepth};
  return make_pair_parameters(grain, surface, rules);
}

double plane_strain_modulus() {
  const Material& a = si();
  const Material& b = sic();
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// A square turned by 45 degrees, its lowest vertex a depth `delta` into the block's top at y = 0:
// the overlap is a right isosceles triangle, chord 2 delta, depth delta.
Overlap corner_overlap(double delta) {
  const double r = 6e-6;
  const std::vector<Vec2> diamond = {{0.0, -delta}, {r, r - delta}, {0.0, 2 * r - delta}, {-r, r - delta}};
  const std::vector<Vec2> block = {{-40e-6, -20e-6}, {40e-6, -20e-6}, {40e-6, 0.0}, {-40e-6, 0.0}};
  return compute_overlap(PlacedPolygon::from(ConvexPolygon::trusted(block)),
                         PlacedPolygon::from(ConvexPolygon::trusted(diamond)));
}

// A flat square face of side L a depth delta into the block.
Overlap flat_overlap(double delta, double side = 10e-6) {
  const std::vector<Vec2> square = {{-side / 2, -delta}, {side / 2, -delta}, {side / 2, side - delta},
                                    {-side / 2, side - delta}};
  const std::vector<Vec2> block = {{-40e-6, -20e-6}, {40e-6, -20e-6}, {40e-6, 0.0}, {-40e-6, 0.0}};
  return compute_overlap(PlacedPolygon::from(ConvexPolygon::trusted(block)),
                         PlacedPolygon::from(ConvexPolygon::trusted(square)));
}

ContactForce press(const Overlap& o, const PairParameters& p, ContactHistory& h, double approach = 0.0) {
  const BodyMotion surface{{0.0, -10e-6}, {}, 0.0};
  const BodyMotion grain{{0.0, 6e-6}, {0.0, -approach}, 0.0};
  return evaluate_contact(o, p, surface, grain, 0.0, h);
}

TEST(SurfaceLawRules, PlasticLawOnlyWhereAMaterialHasAHardness) {
  const PairParameters p = grain_on_silicon();
  EXPECT_EQ(p.law, NormalLaw::kPlastic);
  EXPECT_DOUBLE_EQ(p.yield_force_per_chord, si().vickers_hardness * kDepth);
  EXPECT_NEAR(p.elastic_stiffness, plane_strain_modulus() * kDepth, 1e-9 * p.elastic_stiffness);
  ContactRules area;
  area.surface_law = SurfaceLaw::kArea;
  EXPECT_EQ(grain_on_silicon(area).law, NormalLaw::kArea);
  // SiC on steel: neither has a hardness in the model.
  const ContactSide grain{&sic(), kDepth, 6.7e-12, 6.4e-6, kDepth};
  const ContactSide wire{&builtin_material("steel"), kDepth, INFINITY, 6.4e-6, kDepth};
  EXPECT_EQ(make_pair_parameters(grain, wire, ContactRules{}).law, NormalLaw::kArea);
  // Without a depth the pair cannot yield (its yield force would be 0).
  const ContactSide flat_grain{&sic(), kDepth, 6.7e-12, 6.4e-6};
  const ContactSide flat_surface{&si(), kDepth, INFINITY, 6.4e-6};
  EXPECT_EQ(make_pair_parameters(flat_grain, flat_surface, ContactRules{}).law, NormalLaw::kArea);
}

// E* D is far above the corner's 2 H D, so a corner yields from first touch: the force is the
// hardness on the chord, and the rest of the depth is permanent.
TEST(SurfaceLaw, CornerYieldsAtTheHardnessOnTheChord) {
  const PairParameters p = grain_on_silicon();
  ASSERT_GT(p.elastic_stiffness, 2.0 * p.yield_force_per_chord);
  ContactHistory h;
  for (double delta : {0.02e-6, 0.05e-6, 0.1e-6, 0.2e-6}) {
    SCOPED_TRACE(delta);
    const Overlap o = corner_overlap(delta);
    ASSERT_TRUE(o.overlapping());
    EXPECT_NEAR(contact_chord(o), 2.0 * delta, 1e-9 * delta);
    EXPECT_NEAR(contact_depth(o), delta, 1e-9 * delta);
    const double before = h.plastic_depth;
    const ContactForce f = press(o, p, h, 1.0);
    const double yield = si().vickers_hardness * kDepth * 2.0 * delta;
    EXPECT_TRUE(f.yielding);
    EXPECT_NEAR(f.normal_elastic, yield, 1e-9 * yield);
    EXPECT_EQ(f.normal_damping, 0.0) << "no dashpot while yielding";
    EXPECT_NEAR(h.plastic_depth, delta - yield / p.elastic_stiffness, 1e-9 * delta);
    EXPECT_NEAR(f.plastic_work, yield * (h.plastic_depth - before), 1e-12 * yield * delta);
  }
}

// Unloading from the deepest point is elastic (E* D on the depth above the permanent one), and
// reloading climbs the same line back to the yield force, then yields again.
TEST(SurfaceLaw, UnloadsAndReloadsElastically) {
  const PairParameters p = grain_on_silicon();
  ContactHistory h;
  const double deepest = 0.2e-6;
  const ContactForce top = press(corner_overlap(deepest), p, h);
  const double permanent = h.plastic_depth;
  for (double back : {0.002e-6, 0.01e-6}) {
    ContactHistory unloading = h;
    const ContactForce f = press(corner_overlap(deepest - back), p, unloading);
    EXPECT_FALSE(f.yielding);
    EXPECT_NEAR(f.normal_elastic, p.elastic_stiffness * (deepest - back - permanent), 1e-6 * top.normal_elastic);
    EXPECT_LT(f.normal_elastic, top.normal_elastic);
    EXPECT_EQ(unloading.plastic_depth, permanent);
  }
  // Past the permanent depth the grain sits in its own dent without force.
  ContactHistory open = h;
  EXPECT_EQ(press(corner_overlap(0.5 * permanent), p, open).normal_elastic, 0.0);
  // Deeper than before: yields again.
  ContactHistory reload = h;
  const ContactForce deeper = press(corner_overlap(1.1 * deepest), p, reload);
  EXPECT_TRUE(deeper.yielding);
  EXPECT_GT(reload.plastic_depth, permanent);
}

// A flat face: the elastic force E* D delta is far below its yield force H D L at any depth of
// interest, so it stays elastic, and its dashpot acts.
TEST(SurfaceLaw, FlatFaceStaysElastic) {
  const PairParameters p = grain_on_silicon();
  ContactHistory h;
  const double delta = 0.05e-6;
  const ContactForce f = press(flat_overlap(delta), p, h, 0.5);
  EXPECT_FALSE(f.yielding);
  EXPECT_NEAR(f.normal_elastic, p.elastic_stiffness * delta, 1e-9 * f.normal_elastic);
  EXPECT_LT(f.normal_elastic, p.yield_force_per_chord * 10e-6);
  EXPECT_NEAR(f.normal_damping, p.elastic_damping * 0.5, 1e-12);
  EXPECT_GT(f.normal_damping, 0.0);
  EXPECT_EQ(h.plastic_depth, 0.0);
}

// The area law's dashpot sized on the contact's own stiffness: it grows with the chord, as
// sqrt(k_n chord / (a_i + a_j)), with the flat face's ratio on a strip and the corner's on a
// triangle.
TEST(ContactStiffnessDamping, DashpotFollowsTheChordAndTheShape) {
  ContactRules rules;
  rules.surface_law = SurfaceLaw::kArea;
  const PairParameters p = grain_on_silicon(rules);
  ASSERT_EQ(p.damping_sizing, DampingSizing::kContactStiffness);
  ContactHistory h;
  const double v = 0.3;
  for (double delta : {0.05e-6, 0.2e-6}) {
    const Overlap flat = flat_overlap(delta);
    const ContactForce f = press(flat, p, h, v);
    const double k = p.normal_stiffness * contact_chord(flat) / p.contact_length_sum;
    EXPECT_NEAR(f.normal_damping, 2.0 * p.damping_ratio * std::sqrt(p.effective_mass * k) * v,
                1e-9 * f.normal_damping);
    const Overlap corner = corner_overlap(delta);
    const ContactForce c = press(corner, p, h, v);
    const double kc = p.normal_stiffness * contact_chord(corner) / p.contact_length_sum;
    EXPECT_NEAR(c.normal_damping, 2.0 * p.damping_ratio_corner * std::sqrt(p.effective_mass * kc) * v,
                1e-6 * c.normal_damping);
  }
  // At first touch a corner's chord, and so its dashpot, vanish: at 20 m/s, 1 pm deep, it is
  // a thousandth of the dashpot fixed on k_n (model 2's, a quarter of F_crit there).
  const ContactForce touch = press(corner_overlap(1e-12), p, h, 20.0);
  rules.damping_sizing = DampingSizing::kNormalStiffness;
  const ContactForce fixed = press(corner_overlap(1e-12), grain_on_silicon(rules), h, 20.0);
  EXPECT_GT(fixed.normal_damping, 0.1 * 0.03);
  EXPECT_LT(touch.normal_damping, 1e-3 * fixed.normal_damping);
}

}  // namespace
}  // namespace kerf
