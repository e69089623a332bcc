// The damping ratio that gives a power-law contact its nominal restitution (contact/restitution.h).
#include "contact/restitution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "contact/pair_parameters.h"

namespace kerf {
namespace {

// Unclamped, the linear law is the textbook spring-dashpot: e = exp(-pi zeta / sqrt(1 - zeta^2)).
TEST(PowerLawRestitution, LinearUnclampedIsTheClosedForm) {
  for (double zeta : {0.0, 0.05, 0.2155, 0.4, 0.7}) {
    SCOPED_TRACE(zeta);
    const double closed = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
    EXPECT_NEAR(power_law_restitution(zeta, 1.0, false), closed, 1e-8);
  }
}

// Undamped, every contact is elastic; damped, the clamp lets a flat face leave faster (the
// dashpot may not pull it back), and a corner (stiffening, its dashpot vanishing at first
// touch) keeps more of its speed than a flat face at the same zeta.
TEST(PowerLawRestitution, ShapeAndClampMoveTheRestitution) {
  EXPECT_NEAR(power_law_restitution(0.0, 1.0, true), 1.0, 1e-9);
  EXPECT_NEAR(power_law_restitution(0.0, 2.0, true), 1.0, 1e-9);
  const double zeta = damping_ratio_for_restitution(0.5);
  const double flat_unclamped = power_law_restitution(zeta, 1.0, false);
  const double flat = power_law_restitution(zeta, 1.0, true);
  const double corner = power_law_restitution(zeta, 2.0, true);
  EXPECT_NEAR(flat_unclamped, 0.5, 1e-8);
  EXPECT_GT(flat, flat_unclamped + 0.02);  // 0.55: the clamp matters by 10 %
  EXPECT_LT(corner, flat);
  EXPECT_GT(corner, 0.5);
}

// The inverse: each exponent's zeta gives back the restitution asked for.
TEST(PowerLawRestitution, DampingRatioInvertsTheRestitution) {
  for (double n : {1.0, 1.5, 2.0}) {
    for (bool clamp : {true, false}) {
      for (double e : {0.15, 0.3, 0.5, 0.8, 0.99}) {
        SCOPED_TRACE(::testing::Message() << "n " << n << " clamp " << clamp << " e " << e);
        const double zeta = damping_ratio_for_power_law(e, n, clamp);
        EXPECT_GE(zeta, 0.0);
        EXPECT_LT(zeta, 1.0);
        EXPECT_NEAR(power_law_restitution(zeta, n, clamp), e, 1e-9);
      }
    }
  }
  EXPECT_EQ(damping_ratio_for_power_law(1.0, 2.0, true), 0.0);
}

// Clamped, a contact has a slowest rebound: once the dashpot would pull, the clamp lets it go.
// Unclamped, damping near critical stops it almost dead.
TEST(PowerLawRestitution, ClampedContactsHaveASlowestRebound) {
  EXPECT_NEAR(lowest_reachable_restitution(1.0, true), 0.1355, 0.001);
  EXPECT_NEAR(lowest_reachable_restitution(2.0, true), 0.1113, 0.001);
  EXPECT_LT(lowest_reachable_restitution(1.0, false), 0.01);
  EXPECT_DOUBLE_EQ(minimum_clamped_restitution(), 0.136);
  ContactRules rules;
  rules.normal_restitution = 0.1;
  EXPECT_THROW(validate_contact_rules(rules), std::invalid_argument);
  rules.clamp_tensile_normal_force = false;
  EXPECT_NO_THROW(validate_contact_rules(rules));
}

TEST(PowerLawRestitution, RefusesWhatIsOutOfRange) {
  EXPECT_THROW(damping_ratio_for_power_law(0.0, 1.0, true), std::invalid_argument);
  EXPECT_THROW(damping_ratio_for_power_law(1.5, 1.0, true), std::invalid_argument);
  EXPECT_THROW(power_law_restitution(1.0, 1.0, true), std::invalid_argument);
  EXPECT_THROW(power_law_restitution(0.2, 3.0, true), std::invalid_argument);
  try {
    damping_ratio_for_power_law(-0.5, 2.0, true);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restitution = -0.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 1]"), std::string::npos) << e.what();
  }
}

// The contact model carries both ratios, once; a given damping ratio or the model-2 sizing uses
// one ratio for every shape.
TEST(ContactModel, DampingRatiosFollowTheSizing) {
  ContactRules rules;
  rules.normal_restitution = 0.5;
  const ContactModel m = make_contact_model(rules);
  EXPECT_NEAR(power_law_restitution(m.damping_ratio_flat, 1.0, true), 0.5, 1e-9);
  EXPECT_NEAR(power_law_restitution(m.damping_ratio_corner, 2.0, true), 0.5, 1e-9);
  EXPECT_GT(m.damping_ratio_flat, m.damping_ratio_corner);
  rules.damping_sizing = DampingSizing::kNormalStiffness;
  const ContactModel legacy = make_contact_model(rules);
  EXPECT_EQ(legacy.damping_ratio_flat, damping_ratio_for_restitution(0.5));
  EXPECT_EQ(legacy.damping_ratio_corner, legacy.damping_ratio_flat);
}

}  // namespace
}  // namespace kerf
