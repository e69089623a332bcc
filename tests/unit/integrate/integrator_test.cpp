// The integrators' contract (integrator.h): names, the factory, motions they must reproduce
// to rounding (free fall, prescribed constant velocity), and refusal of misuse.
#include "integrate/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "oscillator.h"

namespace kerf::testing {
namespace {

constexpr IntegratorKind kBoth[] = {IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet};
constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(IntegratorFactory, NamesAndKinds) {
  EXPECT_EQ(integrator_name(IntegratorKind::kGear5), "gear5");
  EXPECT_EQ(integrator_name(IntegratorKind::kVelocityVerlet), "velocity_verlet");
  for (IntegratorKind kind : kBoth) {
    auto integrator = make_integrator(kind, 7);
    EXPECT_EQ(integrator->kind(), kind);
    EXPECT_EQ(integrator->size(), 7u);
  }
}

// Constant acceleration: both methods integrate a quadratic in t exactly, so only rounding
// is left: a few ulps of the state's scale per step at most.
TEST(IntegratorExactness, FreeFallIsExactToRounding) {
  const double g = -9.81, x0 = 0.25, v0 = 3.5;
  const double dt = 1.0 / 1024.0;
  const long steps = 1000;
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    System s({Oscillator{.omega = 0.0, .zeta = 0.0, .x0 = x0, .v0 = v0, .g = g}});
    auto integrator = make_integrator(kind, 1);
    integrator->prime(s.q, s.v, s.a);
    for (long n = 1; n <= steps; ++n) {
      step(*integrator, s, dt);
      // The corrections vanish exactly: the predicted acceleration is the constant one.
      ASSERT_EQ(integrator->last_error().max_position_correction, 0.0);
      ASSERT_EQ(integrator->last_error().max_velocity_correction, 0.0);
    }
    const double t = steps * dt;
    const double scale = std::abs(x0) + std::abs(v0) * t + std::abs(g) * t * t;
    const double tolerance = 4.0 * steps * kEps * scale;
    EXPECT_NEAR(s.q[0], x0 + v0 * t + 0.5 * g * t * t, tolerance);
    EXPECT_NEAR(s.v[0], v0 + g * t, 4.0 * steps * kEps * (std::abs(v0) + std::abs(g) * t));
  }
}

// A fixed or prescribed degree of freedom has a = 0 and keeps its velocity (integrator.h): it
// must move by exactly dt v each step, next to degrees of freedom with forces.
TEST(IntegratorExactness, ZeroAccelerationMovesAtExactlyTheGivenVelocity) {
  const double dt = 1e-3;
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    System s({Oscillator{.zeta = 0.2, .v0 = 1.0},
              Oscillator{.omega = 0.0, .zeta = 0.0, .x0 = 1.25e-4, .v0 = 10.0},
              Oscillator{.omega = 7.0, .x0 = -2.0}});
    auto integrator = make_integrator(kind, s.size());
    integrator->prime(s.q, s.v, s.a);
    for (int n = 0; n < 2000; ++n) {
      const double expected = s.q[1] + dt * 10.0;
      step(*integrator, s, dt);
      ASSERT_EQ(s.q[1], expected) << "step " << n;
      ASSERT_EQ(s.v[1], 10.0) << "step " << n;
    }
  }
}

// ---- misuse --------------------------------------------------------------------------------

TEST(IntegratorMisuse, StepsOutOfOrderAreRefused) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    std::vector<double> q(2, 0.0), v(2, 0.0), a(2, 0.0);
    auto integrator = make_integrator(kind, 2);
    EXPECT_THROW(integrator->predict(0.1, q, v), std::logic_error);  // before prime()
    integrator->prime(q, v, a);
    EXPECT_THROW(integrator->correct(0.1, a, q, v), std::logic_error);  // no predict()
    integrator->predict(0.1, q, v);
    EXPECT_THROW(integrator->predict(0.1, q, v), std::logic_error);  // predict() twice
    EXPECT_THROW(integrator->internal_state(), std::logic_error);    // mid-step checkpoint
    EXPECT_THROW(integrator->correct(0.2, a, q, v), std::invalid_argument);  // another dt
    integrator->correct(0.1, a, q, v);
    EXPECT_NO_THROW(integrator->internal_state());
  }
}

TEST(IntegratorMisuse, BadTimeStepsAndSizesAreRefused) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    std::vector<double> q(2, 0.0), v(2, 0.0), a(2, 0.0), short_array(1, 0.0);
    auto integrator = make_integrator(kind, 2);
    EXPECT_THROW(integrator->prime(q, v, short_array), std::invalid_argument);
    integrator->prime(q, v, a);
    for (double dt : {0.0, -1e-9, std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::quiet_NaN()}) {
      EXPECT_THROW(integrator->predict(dt, q, v), std::invalid_argument) << dt;
    }
    EXPECT_THROW(integrator->predict(0.1, short_array, v), std::invalid_argument);
    integrator->predict(0.1, q, v);
    EXPECT_THROW(integrator->correct(0.1, short_array, q, v), std::invalid_argument);
  }
}

TEST(IntegratorMisuse, OverlappingArraysAreRefused) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    std::vector<double> storage(3, 0.0), a(2, 0.0);
    const std::span<double> q(storage.data(), 2), v(storage.data() + 1, 2);
    auto integrator = make_integrator(kind, 2);
    integrator->prime(q, v, a);
    EXPECT_THROW(integrator->predict(0.1, q, v), std::invalid_argument);
    std::vector<double> separate_v(2, 0.0);
    integrator->predict(0.1, q, separate_v);
    EXPECT_THROW(integrator->correct(0.1, q, q, separate_v), std::invalid_argument);
  }
}

TEST(IntegratorMisuse, RefusesAStateSavedByAnotherIntegrator) {
  std::vector<double> q(3, 0.0), v(3, 0.0), a(3, 1.0);
  auto gear = make_integrator(IntegratorKind::kGear5, 3);
  auto verlet = make_integrator(IntegratorKind::kVelocityVerlet, 3);
  auto small_gear = make_integrator(IntegratorKind::kGear5, 2);
  gear->prime(q, v, a);
  verlet->prime(q, v, a);
  EXPECT_THROW(verlet->restore_internal_state(gear->internal_state()), std::invalid_argument);
  EXPECT_THROW(gear->restore_internal_state(verlet->internal_state()), std::invalid_argument);
  EXPECT_THROW(small_gear->restore_internal_state(gear->internal_state()),
               std::invalid_argument);
  EXPECT_THROW(gear->restore_internal_state(std::vector<double>(gear->internal_state().size())),
               std::invalid_argument);
}

}  // namespace
}  // namespace kerf::testing
