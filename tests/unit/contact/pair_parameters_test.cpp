// Pair rules (docs/model.md section 2): from two bodies to one contact's stiffness, damping and
// friction, and the restitution <-> damping-ratio conversion that sets the damping.
#include "contact/pair_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace kerf {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = INFINITY;

// |actual - expected| <= rel * |expected|.
void expect_relative(double actual, double expected, double rel) {
  EXPECT_LE(std::abs(actual - expected), rel * std::abs(expected))
      << "actual " << actual << ", expected " << expected;
}

// Materials typed in from docs/model.md section 6, so that these tests do not lean on the
// engine's own table (material_test checks that table against the same numbers).
Material sic() { return {"SiC", 3210.0, 3.30e11, 0.17, 0.7, 0.0, 0.0, 0.0}; }
Material si() { return {"Si", 2300.0, 1.27e11, 0.22, 0.5, 9.0e5, 0.03, 10.6e9}; }

// A 12.8 um SiC grain (F500's ds50), a prism of depth d over a square-ish cross-section.
constexpr double kGrainSize = 12.8e-6;
constexpr double kGrainMass = 3210.0 * kGrainSize * kGrainSize * kGrainSize;

// ---- restitution <-> damping ratio -------------------------------------------------------

TEST(RestitutionConversion, RestitutionOneIsUndamped) {
  EXPECT_EQ(damping_ratio_for_restitution(1.0), 0.0);
  EXPECT_EQ(restitution_for_damping_ratio(0.0), 1.0);
}

TEST(RestitutionConversion, MatchesTheIndependentForm) {
  // zeta = 1 / sqrt(1 + (pi / ln e)^2): the same relation solved the other way round.
  for (int percent = 1; percent < 100; ++percent) {
    const double e = percent / 100.0;
    SCOPED_TRACE(e);
    const double expected = 1.0 / std::sqrt(1.0 + std::pow(kPi / std::log(e), 2));
    expect_relative(damping_ratio_for_restitution(e), expected, 1e-13);
  }
}

TEST(RestitutionConversion, TheTwoConversionsAreInverses) {
  for (int percent = 1; percent <= 100; ++percent) {
    const double e = percent / 100.0;
    SCOPED_TRACE(e);
    expect_relative(restitution_for_damping_ratio(damping_ratio_for_restitution(e)), e, 1e-13);
  }
  for (int percent = 0; percent < 100; ++percent) {
    const double zeta = percent / 100.0;
    SCOPED_TRACE(zeta);
    expect_relative(damping_ratio_for_restitution(restitution_for_damping_ratio(zeta)), zeta,
                    1e-12);
  }
}

TEST(RestitutionConversion, LessRestitutionMeansMoreDamping) {
  double previous = damping_ratio_for_restitution(1.0);
  for (int percent = 95; percent > 0; percent -= 5) {
    const double e = percent / 100.0;
    const double zeta = damping_ratio_for_restitution(e);
    EXPECT_GT(zeta, previous) << "e = " << e;
    EXPECT_LT(zeta, 1.0) << "e = " << e;
    previous = zeta;
  }
}

TEST(RestitutionConversion, ALinearSpringDashpotCollisionReboundsWithThatRestitution) {
  // The physical meaning of the conversion: integrate x'' = -x - 2 zeta x' (m = k = 1) from
  // x = 0, x' = 1 until x is back at 0; the exit speed is e. RK4 with linear interpolation of
  // the crossing is accurate to ~1e-9 at this step.
  for (double e : {0.9, 0.5, 0.1}) {
    SCOPED_TRACE(e);
    const double zeta = damping_ratio_for_restitution(e);
    auto acc = [zeta](double x, double v) { return -x - 2.0 * zeta * v; };
    double x = 0.0, v = 1.0;
    const double h = 1e-4;
    for (int step = 0; step < 1000000; ++step) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      if (step > 0 && xn <= 0.0) {
        const double w = x / (x - xn);  // fraction of the step at which x reaches zero
        v = v + w * (vn - v);
        break;
      }
      x = xn;
      v = vn;
    }
    EXPECT_NEAR(-v, e, 1e-6);
  }
}

// ---- stiffness, friction, geometry -------------------------------------------------------

TEST(PairParameters, SeriesRuleForTwoEqualGrainsHalvesTheParticleStiffness) {
  const Material m = sic();
  const ContactSide grain{&m, kGrainSize, kGrainMass, 4.0e-6};
  const ContactRules rules;  // defaults: series, f = 0.1
  const PairParameters p = make_pair_parameters(grain, grain, rules);

  // Two equal springs k = Y d f in series: k / 2. With Y d / 10 as docs/model.md states.
  const double k_n = 3.30e11 * kGrainSize * 0.1 / 2.0;
  expect_relative(p.normal_stiffness, k_n, 1e-14);
  expect_relative(p.tangential_stiffness, k_n / (2.0 * (1.0 + 0.17)), 1e-14);
  // docs/model.md section 9: a 12.8 um grain has k_n ~ 4e5 N/m per particle.
  EXPECT_NEAR(2.0 * p.normal_stiffness, 4.0e5, 0.3e5);
}

TEST(PairParameters, SeriesRuleForUnequalMaterials) {
  const Material a = sic(), b = si();
  const ContactSide grain{&a, kGrainSize, kGrainMass, 4.0e-6};
  const ContactSide other{&b, kGrainSize, kGrainMass, 4.0e-6};
  const PairParameters p = make_pair_parameters(grain, other, ContactRules{});
  // Series springs: the softer one dominates; 1/k = 1/k_i + 1/k_j.
  const double ki = 3.30e11 * kGrainSize * 0.1, kj = 1.27e11 * kGrainSize * 0.1;
  expect_relative(1.0 / p.normal_stiffness, 1.0 / ki + 1.0 / kj, 1e-14);
  const double kti = ki / (2.0 * 1.17), ktj = kj / (2.0 * 1.22);
  expect_relative(1.0 / p.tangential_stiffness, 1.0 / kti + 1.0 / ktj, 1e-14);
  EXPECT_LT(p.normal_stiffness, kj);
}

TEST(PairParameters, ArithmeticMeanRule) {
  const Material a = sic(), b = si();
  const ContactSide grain{&a, kGrainSize, kGrainMass, 4.0e-6};
  const ContactSide other{&b, kGrainSize, kGrainMass, 4.0e-6};
  ContactRules rules;
  rules.stiffness_rule = PairStiffnessRule::kArithmeticMean;
  const PairParameters p = make_pair_parameters(grain, other, rules);
  const double ki = 3.30e11 * kGrainSize * 0.1, kj = 1.27e11 * kGrainSize * 0.1;
  expect_relative(p.normal_stiffness, 0.5 * (ki + kj), 1e-14);
  expect_relative(p.tangential_stiffness, 0.5 * (ki / 2.34 + kj / 2.44), 1e-14);
}

TEST(PairParameters, StiffnessScalesWithTheSizeFraction) {
  const Material m = sic();
  const ContactSide grain{&m, kGrainSize, kGrainMass, 4.0e-6};
  ContactRules rules;
  rules.stiffness_size_fraction = 0.25;
  const PairParameters p = make_pair_parameters(grain, grain, rules);
  expect_relative(p.normal_stiffness, 3.30e11 * kGrainSize * 0.25 / 2.0, 1e-14);
}

TEST(PairParameters, FrictionRules) {
  const Material a = sic(), b = si();  // mu 0.7 against 0.5
  const ContactSide grain{&a, kGrainSize, kGrainMass, 4.0e-6};
  const ContactSide surface{&b, kGrainSize, kInf, 5.0e-6};
  ContactRules rules;
  EXPECT_DOUBLE_EQ(make_pair_parameters(grain, surface, rules).friction, 0.5);
  EXPECT_DOUBLE_EQ(make_pair_parameters(surface, grain, rules).friction, 0.5);
  rules.friction_rule = PairFrictionRule::kArithmeticMean;
  EXPECT_DOUBLE_EQ(make_pair_parameters(grain, surface, rules).friction, 0.6);
}

TEST(PairParameters, ContactLengthIsTheSumOfBothSides) {
  const Material m = sic();
  const ContactSide i{&m, kGrainSize, kGrainMass, 3.0e-6};
  const ContactSide j{&m, kGrainSize, kGrainMass, 5.5e-6};
  EXPECT_DOUBLE_EQ(make_pair_parameters(i, j, ContactRules{}).contact_length_sum, 8.5e-6);
}

// ---- damping -----------------------------------------------------------------------------

TEST(PairParameters, WallOfInfiniteMassLeavesTheGrainsMass) {
  const Material a = sic(), b = si();
  const ContactSide grain{&a, kGrainSize, kGrainMass, 4.0e-6};
  const ContactSide surface{&b, kGrainSize, kInf, 5.0e-6};  // wall: the grain's size
  ContactRules rules;  // restitution 0.5
  rules.damping_sizing = DampingSizing::kNormalStiffness;  // model 2's: zeta of the linear law on k_n
  for (const PairParameters& p :
       {make_pair_parameters(grain, surface, rules), make_pair_parameters(surface, grain, rules)}) {
    EXPECT_EQ(p.effective_mass, kGrainMass);
    const double zeta = 1.0 / std::sqrt(1.0 + std::pow(kPi / std::log(0.5), 2));
    expect_relative(p.damping_ratio, zeta, 1e-14);
    expect_relative(p.normal_damping, 2.0 * zeta * std::sqrt(kGrainMass * p.normal_stiffness),
                    1e-14);
    expect_relative(p.tangential_damping,
                    2.0 * zeta * std::sqrt(kGrainMass * p.tangential_stiffness), 1e-14);
  }
  // Sized on the contact's stiffness (the default), the grain's mass enters the same way:
  // b = zeta sqrt(chord) * 2 sqrt(m k_n / (a_i + a_j)).
  const PairParameters p = make_pair_parameters(grain, surface, ContactRules{});
  expect_relative(p.damping_scale, 2.0 * std::sqrt(kGrainMass * p.normal_stiffness / p.contact_length_sum), 1e-14);
}

TEST(PairParameters, TwoGrainsUseTheReducedMass) {
  const Material m = sic();
  const ContactSide i{&m, kGrainSize, 3.0e-11, 4.0e-6};
  const ContactSide j{&m, kGrainSize, 6.0e-11, 4.0e-6};
  const PairParameters p = make_pair_parameters(i, j, ContactRules{});
  // 1/m_eff = 1/m_i + 1/m_j = (1 + 0.5) / 3e-11.
  expect_relative(p.effective_mass, 2.0e-11, 1e-14);
}

TEST(PairParameters, TwoImmovableBodiesGetZeroDampingNotNaN) {
  const Material a = sic(), b = si();
  const ContactSide wire{&a, kGrainSize, kInf, 4.0e-6};
  const ContactSide surface{&b, kGrainSize, kInf, 5.0e-6};
  const PairParameters p = make_pair_parameters(wire, surface, ContactRules{});
  EXPECT_EQ(p.normal_damping, 0.0);
  EXPECT_EQ(p.tangential_damping, 0.0);
  EXPECT_TRUE(std::isfinite(p.normal_stiffness));
}

TEST(PairParameters, ExplicitDampingRatioOverridesRestitution) {
  const Material m = sic();
  const ContactSide grain{&m, kGrainSize, kGrainMass, 4.0e-6};
  const ContactSide wall{&m, kGrainSize, kInf, 4.0e-6};
  ContactRules rules;
  rules.damping_ratio = 0.3;
  rules.tangential_damping_factor = 0.5;
  const PairParameters p = make_pair_parameters(grain, wall, rules);
  EXPECT_EQ(p.damping_ratio, 0.3);
  expect_relative(p.normal_damping, 0.6 * std::sqrt(kGrainMass * p.normal_stiffness), 1e-14);
  // The tangential dashpot uses zeta_t = zeta * factor.
  expect_relative(p.tangential_damping, 0.3 * std::sqrt(kGrainMass * p.tangential_stiffness),
                  1e-14);
}

TEST(PairParameters, RestitutionOneGivesNoDamping) {
  const Material m = sic();
  const ContactSide grain{&m, kGrainSize, kGrainMass, 4.0e-6};
  ContactRules rules;
  rules.normal_restitution = 1.0;
  const PairParameters p = make_pair_parameters(grain, grain, rules);
  EXPECT_EQ(p.normal_damping, 0.0);
  EXPECT_EQ(p.tangential_damping, 0.0);
}

// ---- validation --------------------------------------------------------------------------

std::string rejection(const ContactRules& rules) {
  try {
    validate_contact_rules(rules);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_rejected(const ContactRules& rules, const std::string& field,
                     const std::string& value, const std::string& range) {
  const std::string message = rejection(rules);
  ASSERT_FALSE(message.empty()) << field << " " << value << " accepted";
  for (const std::string& part : {field, value, range}) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "message \"" << message << "\" lacks \"" << part << "\"";
  }
}

TEST(ValidateContactRules, AcceptsTheDefaultsAndTheRangeEnds) {
  EXPECT_NO_THROW(validate_contact_rules(ContactRules{}));
  ContactRules elastic;
  elastic.normal_restitution = 1.0;
  EXPECT_NO_THROW(validate_contact_rules(elastic));
  ContactRules heavy;
  heavy.damping_ratio = 0.999;
  EXPECT_NO_THROW(validate_contact_rules(heavy));
}

TEST(ValidateContactRules, RejectsRestitutionOutsideZeroToOne) {
  const std::string field = "contact.normal_restitution", range = "(0, 1]";
  ContactRules r;
  r.normal_restitution = 0.0;  // zeta = 1: over-damped, no rebound
  expect_rejected(r, field, "= 0", range);
  r.normal_restitution = 1.5;  // a contact that creates energy
  expect_rejected(r, field, "= 1.5", range);
  r.normal_restitution = -0.5;
  expect_rejected(r, field, "= -0.5", range);
  r.normal_restitution = std::nan("");
  expect_rejected(r, field, "nan", range);
}

TEST(ValidateContactRules, RejectsOverDampingAndNegativeDampingRatio) {
  const std::string field = "contact.damping_ratio", range = "[0, 1)";
  ContactRules r;
  r.damping_ratio = 1.0;  // critical damping: restitution 0, refused
  expect_rejected(r, field, "= 1", range);
  r.damping_ratio = 2.5;
  expect_rejected(r, field, "= 2.5", range);
  r.damping_ratio = -0.25;
  expect_rejected(r, field, "= -0.25", range);
  r.damping_ratio = std::nan("");
  expect_rejected(r, field, "nan", range);
}

TEST(ValidateContactRules, RejectsNonPositiveStiffnessFraction) {
  const std::string field = "contact.stiffness_size_fraction", range = "(0, inf)";
  ContactRules r;
  r.stiffness_size_fraction = 0.0;
  expect_rejected(r, field, "= 0", range);
  r.stiffness_size_fraction = -0.5;
  expect_rejected(r, field, "= -0.5", range);
  r.stiffness_size_fraction = std::nan("");
  expect_rejected(r, field, "nan", range);
  r.stiffness_size_fraction = kInf;  // infinitely stiff contacts: no time step would do
  expect_rejected(r, field, "inf", range);
}

TEST(ValidateContactRules, RejectsNegativeTangentialDampingFactor) {
  ContactRules r;
  r.tangential_damping_factor = -1.0;
  expect_rejected(r, "contact.tangential_damping_factor", "= -1", "[0, inf)");
}

}  // namespace
}  // namespace kerf
