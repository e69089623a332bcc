// The grain's own rotation in the slip velocity (SlipRotation::kRigidBody, the default): the
// material of a grain turning at omega moves at v_x - omega (y - y_c), so the shear torque
// brakes a grain spinning faster than the flow turns it. Checked against the torque by hand,
// against the analytic spin-down of a square, and against the model's literal reading, whose
// torque ignores omega (and so spins a grain up without bound).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "physics/fluid/fluid_forces.h"

namespace kerf {
namespace {

constexpr CouetteFlow kFlow{0.0, 40e-6, 10.0};  // g = 2.5e5 1/s, u(y) = g y
constexpr double kG = 2.5e5;
constexpr double kSide = 12.8e-6;                // a square grain, depth = side
constexpr double kRhoF = 1120.0, kCd = 1.1;
constexpr double kRhoGrain = 3210.0;             // SiC
const Vec2 kCentre{3e-6, 20e-6};                 // mid-gap: u(y_c) = 5 m/s

std::array<Vec2, 4> square() {
  const double h = kSide / 2;
  return {Vec2{kCentre.x - h, kCentre.y - h}, Vec2{kCentre.x + h, kCentre.y - h},
          Vec2{kCentre.x + h, kCentre.y + h}, Vec2{kCentre.x - h, kCentre.y + h}};
}

// The grain moving with the fluid at its centroid, spinning at omega.
FluidLoad load_at(double omega, SlipRotation rule = SlipRotation::kRigidBody) {
  FluidModel model;
  model.slip_rotation = rule;
  const auto v = square();
  return fluid_forces(v, kCentre, {kFlow.u(kCentre.y), 0.0}, omega, kSide, kFlow, SlurryProperties{}, model);
}

// With v_rel(s) = d s (d = g + omega, s = y - y_c over [-L/2, L/2]):
// M = -k integral s * d|d| s|s| ds = -k d|d| L^4 / 32, k = rho_f c_d depth / 2.
double torque_by_hand(double d) { return -0.5 * kRhoF * kCd * kSide * d * std::abs(d) * std::pow(kSide, 4) / 32; }

TEST(FluidSpin, AGrainTurningWithTheShearFeelsNoForceAndNoTorque) {
  const FluidLoad f = load_at(-kG);
  const double scale = std::abs(torque_by_hand(kG));
  EXPECT_LE(std::abs(f.torque), 1e-12 * scale);
  EXPECT_LE(std::abs(f.drag_x), 1e-12 * scale / kSide);
}

TEST(FluidSpin, TorqueBrakesSpinAwayFromTheShearAsWorkedByHand) {
  for (const double excess : {-3e6, -1e5, 2e4, 1e6}) {
    SCOPED_TRACE(excess);
    const FluidLoad f = load_at(-kG + excess);
    EXPECT_NEAR(f.torque, torque_by_hand(excess), 1e-12 * std::abs(torque_by_hand(excess)));
    EXPECT_LT(f.torque * excess, 0.0);  // against the excess: the fluid takes the energy
  }
}

TEST(FluidSpin, LiteralTorqueIgnoresTheSpin) {
  const double still = load_at(0.0, SlipRotation::kIgnored).torque;
  EXPECT_NEAR(still, torque_by_hand(kG), 1e-12 * std::abs(still));
  for (const double omega : {-1e7, -kG, 1e6}) {
    EXPECT_EQ(load_at(omega, SlipRotation::kIgnored).torque, still);
  }
  // Without rotation the two readings agree exactly.
  EXPECT_EQ(load_at(0.0).torque, still);
}

// I omega' = M(omega) with M = -k (omega + g)|omega + g| L^4 / 32 and I = rho d L^4 / 6 per the
// square: the excess e = omega + g obeys e' = -c e|e|, c = 3 rho_f c_d / (32 rho), so
// e(t) = e0 / (1 + c e0 t) for e0 > 0: spin-down to the shear's own rate, never past it.
TEST(FluidSpin, AFastSpinningGrainSpinsDownToTheShearRateAsPredicted) {
  const double inertia = kRhoGrain * kSide * std::pow(kSide, 4) / 6;
  const double c = 3 * kRhoF * kCd / (32 * kRhoGrain);
  const double e0 = 4e6;  // rad/s beyond -g
  const double t_end = 50 / (c * e0);
  const int steps = 20000;
  const double dt = t_end / steps;
  double omega = -kG + e0;
  auto spin_rate = [&](double w) { return load_at(w).torque / inertia; };
  double worst = 0.0;
  for (int k = 1; k <= steps; ++k) {  // classical Runge-Kutta, fine enough to test the torque
    const double k1 = spin_rate(omega), k2 = spin_rate(omega + 0.5 * dt * k1);
    const double k3 = spin_rate(omega + 0.5 * dt * k2), k4 = spin_rate(omega + dt * k3);
    omega += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double predicted = e0 / (1 + c * e0 * k * dt);
    worst = std::max(worst, std::abs((omega + kG) - predicted) / predicted);
    ASSERT_GT(omega + kG, 0.0) << "overshot the shear rate at step " << k;
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(omega + kG, e0 / 51, 1e-6 * e0 / 51);
}

TEST(FluidSpin, ANonFiniteSpinIsNamed) {
  try {
    load_at(NAN);
    FAIL() << "accepted a NaN angular velocity";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angular velocity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kerf
