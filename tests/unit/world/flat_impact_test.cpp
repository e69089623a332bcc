// Flat-face normal impact: the overlap area is edge x penetration, so the contact is a linear
// spring-dashpot, and restitution and contact time have closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cases/impacts.h"

namespace kerf {
namespace {

struct ClosedForm {
  double restitution;
  double contact_time;
};

// Derived here from the pair constants, not taken from the engine's own closed form: with
// A0 = d delta, Fn = k_n d delta / (a_i + a_j) + b delta', a spring k_eff = k_n d/(a_i+a_j),
// and b sized on it (zeta sqrt(chord d) times the pair's damping scale), or on k_n (model 2).
ClosedForm closed_form(const ImpactSpec& spec) {
  const ImpactCase c = make_impact(spec);
  const World w(c.bodies, c.options);
  const PairParameters p = w.pair_parameters(0, 1);
  const double k_eff = p.normal_stiffness * spec.size / p.contact_length_sum;
  const double m = w.mass(0);  // the wall is fixed: the reduced mass is the square's
  const double omega = std::sqrt(k_eff / m);
  const double b = p.damping_sizing == DampingSizing::kContactStiffness
                       ? p.damping_ratio * p.damping_scale * std::sqrt(spec.size)
                       : p.normal_damping;
  const double zeta = b / (2.0 * std::sqrt(m * k_eff));
  const double root = std::sqrt(1.0 - zeta * zeta);
  return {std::exp(-std::numbers::pi * zeta / root), std::numbers::pi / (omega * root)};
}

class FlatImpactTest : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(FlatImpactTest, RestitutionAndContactTimeMatchTheLinearSpringDashpot) {
  for (double restitution : {0.5, 0.9}) {
    ImpactSpec spec;
    spec.restitution = restitution;
    spec.integrator = GetParam();
    const ClosedForm exact = closed_form(spec);
    spec.time_step = exact.contact_time / 50;
    const ImpactOutcome r = run_impact(spec);
    EXPECT_NEAR(r.restitution, exact.restitution, 0.01 * exact.restitution) << restitution;
    EXPECT_NEAR(r.contact_time, exact.contact_time, 0.01 * exact.contact_time) << restitution;
  }
}

TEST_P(FlatImpactTest, ElasticImpactKeepsItsSpeed) {
  ImpactSpec spec;
  spec.restitution = 1.0;
  spec.integrator = GetParam();
  spec.time_step = closed_form(spec).contact_time / 50;
  EXPECT_NEAR(run_impact(spec).restitution, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, FlatImpactTest,
                         ::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                         [](const auto& p) { return std::string(integrator_name(p.param)); });

}  // namespace
}  // namespace kerf
