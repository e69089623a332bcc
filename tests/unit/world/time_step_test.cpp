// The automatic time step (world/time_step.h, docs/model.md section 8), against the rule worked
// by hand: for the stiffest pair, k_eff = k_n * (smaller circumdiameter) / (a_i + a_j) under the
// area law and k_e = E* D under the plastic law; omega_0 the larger of sqrt(k_eff / m_eff) and
// sqrt(k_eff r^2 / I) of each free body; t_c = pi / (omega_0 sqrt(1 - zeta^2)) with zeta the
// flat face's damping ratio; dt = t_c / steps_per_collision. And the reason names the pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "contact/restitution.h"
#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::regular;

double plane_strain(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double contact_time(double omega, double zeta) { return std::numbers::pi / (omega * std::sqrt(1.0 - zeta * zeta)); }

TEST(TimeStep, TwoGrainsAreTheAreaLawsStiffestPair) {
  // A hexagon of 12.8 um and a pentagon of 6 um, apart: SiC on SiC, the area law.
  const double d1 = 12.8e-6, d2 = 6e-6;
  std::vector<BodySpec> b = {grain("big", regular(6, 0.55 * d1, {0.0, 0.0}, 0.1), d1),
                             grain("small", regular(5, 0.6 * d2, {30e-6, 0.0}, 0.2), d2)};
  WorldOptions o;
  const World w(b, o);
  const Material& sic = builtin_material("SiC");
  const double k1 = sic.youngs_modulus * d1 * 0.1, k2 = sic.youngs_modulus * d2 * 0.1;
  const double k_n = k1 * k2 / (k1 + k2);
  const double chord = 2.0 * std::min(w.circumradius(0), w.circumradius(1));
  const double k_eff = k_n * chord / (w.contact_length(0) + w.contact_length(1));
  const double m_eff = w.mass(0) * w.mass(1) / (w.mass(0) + w.mass(1));
  double omega2 = k_eff / m_eff;
  for (int i : {0, 1}) omega2 = std::max(omega2, k_eff * w.circumradius(i) * w.circumradius(i) / w.moment_of_inertia(i));
  const double zeta = damping_ratio_for_power_law(0.5, 1.0, true);
  const double t_c = contact_time(std::sqrt(omega2), zeta);
  const TimeStepChoice& c = w.time_step_choice();
  EXPECT_NEAR(c.contact_time, t_c, 1e-12 * t_c);
  EXPECT_NEAR(c.dt, t_c / 50.0, 1e-12 * t_c);
  EXPECT_NE(c.reason.find("body 0 ('big') against body 1 ('small')"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("dt = t_c / 50"), std::string::npos) << c.reason;
}

TEST(TimeStep, AGrainOnSiliconIsThePlasticLawsElasticBranch) {
  const double d = 9e-6;
  BodySpec g = grain("grain", regular(7, 0.55 * d, {0.0, 10e-6}, 0.0), d);
  BodySpec s = testing::wall("silicon", rectangle({-50e-6, -20e-6}, {50e-6, 0.0}), d, &builtin_material("Si"));
  s.contact_length_rule = ContactLengthRule::kPartner;
  WorldOptions o;
  o.steps_per_collision = 40;
  const World w({g, s}, o);
  const double k_e = plane_strain(builtin_material("SiC"), builtin_material("Si")) * d;
  const double r = w.circumradius(0);
  const double omega = std::sqrt(std::max(k_e / w.mass(0), k_e * r * r / w.moment_of_inertia(0)));
  const double t_c = contact_time(omega, damping_ratio_for_power_law(0.5, 1.0, true));
  EXPECT_NEAR(w.time_step_choice().contact_time, t_c, 1e-12 * t_c);
  EXPECT_NEAR(w.dt(), t_c / 40.0, 1e-12 * t_c);
  // The area law instead: softer, a longer step.
  o.contact.surface_law = SurfaceLaw::kArea;
  EXPECT_GT(World({g, s}, o).dt(), 1.5 * w.dt());
}

TEST(TimeStep, AGivenStepIsKeptAndSaysSo) {
  const double d = 12.8e-6;
  WorldOptions o;
  o.time_step = 1e-11;
  const World w({grain("a", regular(6, 0.55 * d, {0.0, 0.0}, 0.0), d), grain("b", regular(6, 0.55 * d, {30e-6, 0.0}, 0.0), d)}, o);
  EXPECT_EQ(w.dt(), 1e-11);
  EXPECT_NE(w.time_step_choice().reason.find("as given"), std::string::npos) << w.time_step_choice().reason;
}

}  // namespace
}  // namespace kerf
