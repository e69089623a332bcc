// Oblique impact of a near-disc on a flat wall, after Chung & Ooi (2011), test 4: the friction
// law against rigid-body impulse theory.
//
// A regular 16-gon (circumradius R, a vertex down) hits a fixed wall with normal speed v_n and
// tangential speed v_t. Pair friction mu = min(SiC 0.7, Si 0.5) = 0.5. With impulses J_n
// (normal) and J_t (tangential, opposing the slip), the centroid and the spin change by
// dv_n = J_n/m, dv_t = -J_t/m, domega = -J_t R/I, so the slip of the contact point,
// u = v_t + omega R, falls by J_t (1/m + R^2/I). Coulomb friction bounds J_t <= mu J_n with
// J_n = m (1 + e_n) v_n, so the contact slides throughout iff the slip cannot be used up:
//
//   v_t / v_n > rho_c = mu (1 + e_n) (1 + m R^2 / I),
//
// and then J_t / J_n = mu and the rebound spin is |omega| = mu (1 + e_n) v_n m R / I. Below
// rho_c the slip stops and the contact sticks: for rigid bodies J_t / J_n = mu rho / rho_c.
// R is the lever arm of the tangential force, the distance from the centroid to the contact
// point: the circumradius for a vertex contact, less the overlap's depth (measured 0.4% at
// most here). e_n is the measured normal restitution of the same run.
//
// The Cundall-Strack spring (docs/model.md section 2) does not change the sliding result: while
// the cap binds the force is mu Fn whatever the spring holds. It does change sticking: the
// spring stores the stopped slip and gives part of it back, so J_t / J_n below rho_c is the
// rigid value only approximately (at 0.5 rho_c measured 0.9984 and 0.974 of it for the rules'
// restitution 0.5 and 0.9).
//
// Measured (both integrators agree to 4 digits): sliding J_t / J_n = mu to 6 digits, spin
// 1.0015 and 1.0040 of the prediction; transition (first J_t / J_n >= 0.98 mu) at 0.985 rho_c
// (rules 0.5, rho_c = 1.547) and 0.970 rho_c (rules 0.9, rho_c = 2.198), predicted 0.98.
//
// Restitution. ContactRules.normal_restitution sets the dashpot for a flat face. A vertex
// contact is much softer at these depths, so with the rules' 0.5 the vertex impact is nearly
// critically damped and keeps e_n = 0.014-0.025; the rules' 0.9 gives e_n = 0.44-0.45. Both are
// tested: rho_c differs by 40% between them, so the e_n in the criterion is tested too.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::rect;
using testing::regular;
using testing::wall;

struct Rebound {
  double ratio;             // v_t / v_n of the impact
  double normal_restitution;  // e_n, measured
  double impulse_ratio;     // J_t / J_n
  double spin;              // omega after the impact, rad/s
  double critical_ratio;    // rho_c with this run's e_n
  double predicted_spin;    // -mu (1 + e_n) v_n m R / I (clockwise for v_t > 0)
  int sliding_steps = 0, sticking_steps = 0;
};

class ObliqueImpact {
 public:
  ObliqueImpact(IntegratorKind integrator, double rules_restitution)
      : integrator_(integrator), rules_restitution_(rules_restitution) {}

  double friction() const { return 0.5; }  // min(SiC 0.7, Si 0.5), checked below

  Rebound run(double ratio) const {
    const double r = circumradius();
    // A vertex straight down, 1 nm above the wall.
    BodySpec g = grain("16-gon", regular(16, r, {0.0, r + 1e-9}, -0.5 * std::numbers::pi), kSize,
                       {ratio * kNormalSpeed, -kNormalSpeed});
    BodySpec w = wall("wall", rect({-50 * kSize, -2 * kSize}, {50 * kSize, 0.0}), kSize, silicon());
    w.contact_length = r;  // the 16-gon's a_i, as in the other impact tests
    WorldOptions o;
    o.integrator = integrator_;
    o.contact.normal_restitution = rules_restitution_;
    // The friction law under the area law with model 2's dashpot, whose restitutions the header
    // quotes; the plastic law's shorter, stiffer contact is not what the rigid theory compares.
    o.contact.surface_law = SurfaceLaw::kArea;
    o.contact.damping_sizing = DampingSizing::kNormalStiffness;
    World world({g, w}, o);
    EXPECT_EQ(world.pair_parameters(0, 1).friction, friction());

    Rebound out;
    bool touched = false;
    while (world.steps() < 1'000'000) {
      world.step();
      const std::vector<ContactReport> c = world.contacts();
      if (!c.empty()) {
        touched = true;
        (c[0].sliding ? out.sliding_steps : out.sticking_steps)++;
      } else if (touched) {
        break;
      }
    }
    EXPECT_TRUE(touched && world.contacts().empty()) << "ratio " << ratio;
    const double m = world.mass(0), inertia = world.moment_of_inertia(0);
    const Vec2 v = world.velocity(0);
    out.ratio = ratio;
    out.normal_restitution = v.y / kNormalSpeed;
    const double jn = m * (v.y + kNormalSpeed);
    const double jt = m * (ratio * kNormalSpeed - v.x);
    out.impulse_ratio = jt / jn;
    out.spin = world.angular_velocity(0);
    const double e = out.normal_restitution;
    out.critical_ratio = friction() * (1.0 + e) * (1.0 + m * r * r / inertia);
    out.predicted_spin = -friction() * (1.0 + e) * kNormalSpeed * m * r / inertia;
    return out;
  }

 private:
  static constexpr double kSize = 12.8e-6;      // d: circumdiameter, depth, stiffness size
  static constexpr double kNormalSpeed = 1.0;   // m/s
  static double circumradius() { return 0.5 * kSize; }
  static const Material* silicon() {
    static const Material si = *find_builtin_material("Si");
    return &si;
  }

  IntegratorKind integrator_;
  double rules_restitution_;
};

using Case = std::tuple<IntegratorKind, double>;  // integrator, rules' normal restitution

std::string name_of(const ::testing::TestParamInfo<Case>& param_info) {
  const double e = std::get<1>(param_info.param);
  return std::string(integrator_name(std::get<0>(param_info.param))) + "_rules_restitution_" +
         std::to_string(static_cast<int>(std::lround(10 * e)));
}

class ObliqueImpactTest : public ::testing::TestWithParam<Case> {
 protected:
  ObliqueImpact impact() const { return {std::get<0>(GetParam()), std::get<1>(GetParam())}; }
  // rho_c from a run that surely slides (e_n barely depends on the ratio there).
  double critical_ratio() const { return impact().run(5.0).critical_ratio; }
};

// Far above rho_c the contact slides throughout: J_t / J_n = mu (the cap binds at every step,
// so only the normal's tilt and rounding could move it: 1%), and the spin is the impulse
// theory's within 2% (the lever arm is R less up to 0.4% of overlap depth, varying through the
// contact).
TEST_P(ObliqueImpactTest, SlidingThroughoutWellAboveTheCriticalRatio) {
  const ObliqueImpact impact = this->impact();
  const Rebound r = impact.run(2.0 * critical_ratio());
  EXPECT_EQ(r.sticking_steps, 0);
  EXPECT_NEAR(r.impulse_ratio, impact.friction(), 0.01 * impact.friction());
  EXPECT_NEAR(r.spin / r.predicted_spin, 1.0, 0.02) << "spin " << r.spin;
}

// Far below rho_c the slip stops: the contact sticks for part of the impact and J_t / J_n stays
// below mu, near the rigid value mu rho / rho_c (10%: the tangential spring gives back part of
// the stopped slip, measured up to 2.6%).
TEST_P(ObliqueImpactTest, SticksWellBelowTheCriticalRatio) {
  const ObliqueImpact impact = this->impact();
  const Rebound r = impact.run(0.5 * critical_ratio());
  EXPECT_GT(r.sticking_steps, 0);
  EXPECT_LT(r.impulse_ratio, 0.9 * impact.friction());
  const double rigid = impact.friction() * r.ratio / r.critical_ratio;
  EXPECT_NEAR(r.impulse_ratio, rigid, 0.1 * rigid);
}

// The transition. Rigid theory: J_t / J_n = mu min(1, rho / rho_c), so J_t / J_n first comes
// within 2% of mu at rho = 0.98 rho_c. The ladder steps by 0.5% of rho_c from 0.85 to 1.10.
// Tolerance 3% of rho_c: one ladder step, plus the change of e_n (and so of rho_c) along the
// ladder (< 0.5%), plus the spring's departure from the rigid stick value near the transition
// (up to 2.6% well below rho_c, ~1% near it).
TEST_P(ObliqueImpactTest, TransitionToSlidingIsAtTheCriticalRatio) {
  const ObliqueImpact impact = this->impact();
  const double rho_c = critical_ratio();
  const Rebound* first = nullptr;
  std::vector<Rebound> ladder;
  for (int k = 0; k <= 50; ++k) ladder.push_back(impact.run((0.85 + 0.005 * k) * rho_c));
  for (const Rebound& r : ladder) {
    // J_t / J_n never exceeds mu (Coulomb), at any angle.
    EXPECT_LE(r.impulse_ratio, impact.friction() * (1.0 + 1e-6)) << "ratio " << r.ratio;
    if (first == nullptr && r.impulse_ratio >= 0.98 * impact.friction()) first = &r;
  }
  ASSERT_NE(first, nullptr) << "J_t / J_n never reached 0.98 mu up to 1.1 rho_c";
  EXPECT_NEAR(first->ratio / first->critical_ratio, 0.98, 0.03)
      << "transition at v_t/v_n = " << first->ratio << ", rho_c = " << first->critical_ratio
      << " (e_n = " << first->normal_restitution << ")";
}

INSTANTIATE_TEST_SUITE_P(
    IntegratorsAndDamping, ObliqueImpactTest,
    ::testing::Combine(::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                       ::testing::Values(0.5, 0.9)),
    name_of);

}  // namespace
}  // namespace kerf
