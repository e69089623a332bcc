// Accuracy against closed-form solutions (docs/model.md section 3: Gear, compared with Verlet):
// the harmonic and the damped oscillator, observed orders of the global error, Verlet's
// energy, and the integrators' own error estimates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "oscillator.h"

namespace kerf::testing {
namespace {

constexpr IntegratorKind kGear = IntegratorKind::kGear5;
constexpr IntegratorKind kVerlet = IntegratorKind::kVelocityVerlet;
constexpr double kPeriods = 5.0;  // omega = 2 pi: one period per second

void expect_order_between(IntegratorKind kind, const Oscillator& o, Start how,
                          std::vector<long> steps_per_period, double low, double high) {
  for (long n : steps_per_period) {
    const long steps = static_cast<long>(kPeriods) * n;
    const double order = observed_order(kind, o, kPeriods, steps, how);
    EXPECT_GE(order, low) << integrator_name(kind) << ", " << n << " -> " << 2 * n
                          << " steps per period";
    EXPECT_LE(order, high) << integrator_name(kind) << ", " << n << " -> " << 2 * n
                           << " steps per period";
  }
}

// ---- harmonic oscillator x'' = -omega^2 x ----------------------------------------------------

// Velocity Verlet on x'' = -omega^2 x is a linear map with trace 2 - theta^2 (theta = omega
// dt) and the invariant v^2 + omega^2 (1 - theta^2/4) x^2, so from x0 = 1, v0 = 0 its exact
// discrete solution is x_n = cos(n psi), v_n = -omega sqrt(1 - theta^2/4) sin(n psi) with
// cos psi = 1 - theta^2/2. Matching it to rounding checks every term of the implementation.
TEST(HarmonicOscillator, VerletFollowsItsExactDiscreteSolution) {
  const Oscillator o;
  const double dt = 1.0 / 64.0;
  const double theta = o.omega * dt;
  const double psi = std::acos(1.0 - 0.5 * theta * theta);
  const double speed = o.omega * std::sqrt(1.0 - 0.25 * theta * theta);
  System s({o});
  auto verlet = make_integrator(kVerlet, 1);
  verlet->prime(s.q, s.v, s.a);
  for (int n = 1; n <= 640; ++n) {
    step(*verlet, s, dt);
    ASSERT_NEAR(s.q[0], std::cos(n * psi), 1e-12) << "step " << n;
    ASSERT_NEAR(s.v[0], -speed * std::sin(n * psi), 1e-11) << "step " << n;
  }
}

TEST(HarmonicOscillator, BothConvergeToTheExactSolution) {
  const Oscillator o;
  // Verlet's error is its phase error: psi/dt - omega = omega theta^2/24 + O(theta^4), so after
  // t = 5 it is 5 omega theta^2/24 to leading order (5.0e-4 at 320 steps per period).
  const long steps = 320 * static_cast<long>(kPeriods);
  const double theta = o.omega * kPeriods / static_cast<double>(steps);
  const double verlet_error = global_error(kVerlet, o, kPeriods, steps);
  EXPECT_NEAR(verlet_error, kPeriods * o.omega * theta * theta / 24.0,
              0.01 * kPeriods * o.omega * theta * theta / 24.0);
  EXPECT_LT(global_error(kGear, o, kPeriods, steps), 1e-8);
}

TEST(HarmonicOscillator, VerletIsSecondOrder) {
  expect_order_between(kVerlet, Oscillator{}, Start::kPrime, {40, 80, 160}, 1.95, 2.05);
}

// Gear's local truncation error is O(dt^6), so the global error is O(dt^5) from a consistent
// start (measured: 5.42, 5.19, 5.07, 5.02 from 20 -> 40 to 160 -> 320 steps per period).
TEST(HarmonicOscillator, GearIsFifthOrderFromAConsistentStart) {
  expect_order_between(kGear, Oscillator{}, Start::kConsistent, {20, 40, 80, 160}, 4.8, 5.5);
}

// prime() sets r3..r5 = 0. From rest the third derivative -omega^2 v0 is 0, so r3 is right and
// the first wrong value is r4 (an O(dt^4) error): the order stays well above Verlet's at
// moderate dt and drifts slowly down (measured 5.36, 5.06, 4.85, 4.67, 4.50, 4.32 from 20 -> 40
// to 640 -> 1280 steps per period).
TEST(HarmonicOscillator, GearFromPrimeAtRestIsAtLeastFourthOrderAtModerateSteps) {
  expect_order_between(kGear, Oscillator{}, Start::kPrime, {20, 40, 80, 160}, 4.0, 5.5);
}

// Verlet is symplectic: its energy oscillates but does not drift. It conserves exactly the
// modified energy K = v^2 + omega^2 (1 - s) x^2 with s = theta^2/4 (above), so E = (v^2 +
// omega^2 x^2)/2 lies between E0 (1 - s) and E0 (x0 = 1, v0 = 0 starts at the top) and reaches
// E0 (1 - s) whenever x = 0: over many periods max |E - E0|/E0 = s, bounded and ~ dt^2.
TEST(HarmonicOscillator, VerletEnergyErrorIsBoundedAndScalesWithDtSquared) {
  const Oscillator o;
  const long steps = 100000;
  const long last_periods = 10;
  for (long steps_per_period : {100, 200}) {
    SCOPED_TRACE(steps_per_period);
    const double dt = 1.0 / static_cast<double>(steps_per_period);
    const double s = 0.25 * (o.omega * dt) * (o.omega * dt);
    System sys({o});
    auto verlet = make_integrator(kVerlet, 1);
    verlet->prime(sys.q, sys.v, sys.a);
    const double w2 = o.omega * o.omega;
    const double e0 = 0.5 * w2;
    const double k0 = w2 * (1.0 - s);
    double max_deviation = 0.0, max_deviation_at_end = 0.0, max_modified_drift = 0.0;
    for (long n = 0; n < steps; ++n) {
      step(*verlet, sys, dt);
      const double x = sys.q[0], v = sys.v[0];
      const double deviation = std::abs(0.5 * (v * v + w2 * x * x) - e0) / e0;
      max_deviation = std::max(max_deviation, deviation);
      if (n >= steps - last_periods * steps_per_period) {
        max_deviation_at_end = std::max(max_deviation_at_end, deviation);
      }
      max_modified_drift =
          std::max(max_modified_drift, std::abs(v * v + w2 * (1.0 - s) * x * x - k0) / k0);
    }
    EXPECT_LE(max_deviation, s * (1.0 + 1e-9) + 1e-12);
    EXPECT_GE(max_deviation_at_end, 0.999 * s);  // the oscillation neither grows nor decays
    // No secular drift: K stays constant to rounding over 1e5 steps (a drift of even 1e-3 s
    // per run would show here).
    EXPECT_LT(max_modified_drift, 1e-10);
  }
}

// ---- damped oscillator x'' = -omega^2 x - 2 zeta omega x' -----------------------------------

// The velocity-dependent force is evaluated at Verlet's explicit estimate v + a_old dt, which
// is O(dt^2) off; that costs O(dt^3) per step, so Verlet stays second order (measured 2.02,
// 2.02, 2.01, 2.01 for zeta = 0.1).
TEST(DampedOscillator, VerletIsSecondOrder) {
  for (double zeta : {0.1, 0.3}) {
    SCOPED_TRACE(zeta);
    expect_order_between(kVerlet, Oscillator{.zeta = zeta}, Start::kPrime, {40, 80, 160, 320},
                         1.9, 2.1);
  }
}

// The corrector set with c0 = 3/16 keeps Gear fifth order with velocity-dependent forces
// (measured 5.25, 5.13, 5.07, 5.04 for zeta = 0.1).
TEST(DampedOscillator, GearIsFifthOrderFromAConsistentStart) {
  for (double zeta : {0.1, 0.2}) {
    SCOPED_TRACE(zeta);
    expect_order_between(kGear, Oscillator{.zeta = zeta}, Start::kConsistent, {40, 80, 160},
                         4.8, 5.5);
  }
}

// With damping the third derivative at t = 0 is 2 zeta omega^3 x0, not 0: prime()'s r3 = 0 is
// off by O(dt^3), which leaves an O(dt^2) offset in x and v (gear5.h). The global error is then
// second order, like Verlet's (measured 2.004, 2.000, 2.000), yet still below Verlet's.
TEST(DampedOscillator, GearFromPrimeCarriesASecondOrderStartOffset) {
  const Oscillator o{.zeta = 0.1};
  expect_order_between(kGear, o, Start::kPrime, {160, 320, 640}, 1.9, 2.1);
  for (long n : {40, 160, 640}) {
    const long steps = static_cast<long>(kPeriods) * n;
    EXPECT_LT(global_error(kGear, o, kPeriods, steps), global_error(kVerlet, o, kPeriods, steps))
        << n << " steps per period";
  }
}

// After one damped period T_d = 2 pi / omega_d the amplitude has fallen by exactly
// exp(-zeta omega T_d) = exp(-2 pi zeta / sqrt(1 - zeta^2)) (x0 = 1, v0 = 0 starts at a peak).
// The tolerance shrinks with theta = omega dt as theta^p for a method of order p (an error
// constant below 1; measured 0.16 for Verlet, 0.1 for Gear from the consistent start), and each
// halving of dt must shrink the error at least as the order says (measured: Verlet 4.0-4.1;
// Gear from the consistent start 27.5-31.9; from prime() 17.7-25.8, still short of the
// asymptotic 4 that the start offset will give).
TEST(DampedOscillator, AmplitudeRatioAfterOnePeriod) {
  const double zeta = 0.2;
  const Oscillator o{.zeta = zeta};
  const double expected = std::exp(-2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double period = 2.0 * kPi / o.damped_omega();
  struct Case {
    IntegratorKind kind;
    Start how;
    double order;               // for the tolerance theta^order
    double min_halving_ratio;   // error(dt) / error(dt/2)
  };
  for (const Case& c : {Case{kVerlet, Start::kPrime, 2.0, 3.5},
                        Case{kGear, Start::kPrime, 2.0, 3.5},
                        Case{kGear, Start::kConsistent, 5.0, std::exp2(4.5)}}) {
    SCOPED_TRACE(std::string(integrator_name(c.kind)) +
                 (c.how == Start::kPrime ? ", prime()" : ", consistent start"));
    double previous_error = 0.0;
    for (long n : {25, 50, 100, 200, 400}) {
      SCOPED_TRACE(n);
      System s({o});
      auto integrator = make_integrator(c.kind, 1);
      start(*integrator, s, c.how);
      const double dt = period / static_cast<double>(n);
      run(*integrator, s, dt, n);
      const double error = std::abs(s.q[0] / o.x0 - expected);
      EXPECT_LE(error, std::pow(o.omega * dt, c.order));
      if (previous_error > 0.0) {
        EXPECT_GE(previous_error / error, c.min_halving_ratio);
      }
      previous_error = error;
    }
  }
}

// ---- the integrators' own error estimates ---------------------------------------------------

// Gear: delta is the predictor's error in dt^2/2 a, O(dt^2 dt^4), so the position correction
// c0 delta is O(dt^6) and the velocity correction c1 delta / dt O(dt^5). Measured in the second
// and third periods, after prime()'s start-up transient has died out.
TEST(ErrorEstimate, GearCorrectionsShrinkWithHighPowersOfDt) {
  const Oscillator o{.zeta = 0.1};
  auto largest_corrections = [&](long n) {
    System s({o});
    auto gear = make_integrator(kGear, 1);
    gear->prime(s.q, s.v, s.a);
    const double dt = 1.0 / static_cast<double>(n);
    run(*gear, s, dt, n);
    StepErrorEstimate largest;
    for (long k = 0; k < 2 * n; ++k) {
      step(*gear, s, dt);
      largest.max_position_correction =
          std::max(largest.max_position_correction, gear->last_error().max_position_correction);
      largest.max_velocity_correction =
          std::max(largest.max_velocity_correction, gear->last_error().max_velocity_correction);
    }
    return largest;
  };
  for (long n : {50, 100, 200}) {
    SCOPED_TRACE(n);
    const StepErrorEstimate coarse = largest_corrections(n), fine = largest_corrections(2 * n);
    const double position_order =
        std::log2(coarse.max_position_correction / fine.max_position_correction);
    const double velocity_order =
        std::log2(coarse.max_velocity_correction / fine.max_velocity_correction);
    EXPECT_NEAR(position_order, 6.0, 0.3);
    EXPECT_NEAR(velocity_order, 5.0, 0.3);
  }
}

// Verlet: v_corrected - v_estimate = (a_new - a_old) dt/2 = -omega^2 (x_new - x) dt/2, whose
// largest value over a period is omega^3 dt^2/2 (1 + O(theta^2)) for unit amplitude.
TEST(ErrorEstimate, VerletVelocityCorrectionIsHalfTheJerkTimesDtSquared) {
  const Oscillator o;
  for (long n : {50, 100, 200, 400}) {
    SCOPED_TRACE(n);
    System s({o});
    auto verlet = make_integrator(kVerlet, 1);
    verlet->prime(s.q, s.v, s.a);
    const double dt = 1.0 / static_cast<double>(n);
    double largest = 0.0;
    for (long k = 0; k < n; ++k) {
      step(*verlet, s, dt);
      EXPECT_EQ(verlet->last_error().max_position_correction, 0.0);
      largest = std::max(largest, verlet->last_error().max_velocity_correction);
    }
    const double expected = 0.5 * std::pow(o.omega, 3) * dt * dt;
    EXPECT_NEAR(largest, expected, 0.01 * expected);
  }
}

}  // namespace
}  // namespace kerf::testing
