// Resuming from a checkpoint (q, v and internal_state()) gives bit-identical runs
// (determinism is part of the contract), and a change of dt between steps keeps both integrators
// accurate (Gear rescales its stored derivatives, gear5.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "oscillator.h"

namespace kerf::testing {
namespace {

constexpr IntegratorKind kGear = IntegratorKind::kGear5;
constexpr IntegratorKind kVerlet = IntegratorKind::kVelocityVerlet;
constexpr IntegratorKind kBoth[] = {kGear, kVerlet};
constexpr double kPeriods = 5.0;  // omega = 2 pi: one period per second

// Velocity-dependent forces (so Verlet's estimate matters), different frequencies, free fall
// and a prescribed degree of freedom.
System mixed_system() {
  return System({Oscillator{.zeta = 0.2, .v0 = 0.3},
                 Oscillator{.omega = 17.0, .zeta = 0.05, .x0 = -0.5, .v0 = 2.0},
                 Oscillator{.omega = 0.0, .zeta = 0.0, .x0 = 1.25e-4, .v0 = 10.0},
                 Oscillator{.omega = 0.0, .zeta = 0.0, .x0 = 0.0, .v0 = 1.0, .g = -9.81},
                 Oscillator{.omega = 3.0, .zeta = 0.6, .x0 = 0.1}});
}

// The time step of step n (0-based): constant, or changing at n = 100.
using DtSchedule = double (*)(long n);
double constant_dt(long) { return 1e-3; }
double dt_changes_at_100(long n) { return n < 100 ? 1e-3 : 0.7e-3; }

void run_steps(Integrator& integrator, System& s, DtSchedule dt, long from, long to) {
  for (long n = from; n < to; ++n) step(integrator, s, dt(n));
}

void expect_bit_identical(const System& resumed, const System& uninterrupted) {
  for (size_t i = 0; i < resumed.size(); ++i) {
    EXPECT_EQ(resumed.q[i], uninterrupted.q[i]) << "q[" << i << "]";
    EXPECT_EQ(resumed.v[i], uninterrupted.v[i]) << "v[" << i << "]";
  }
}

// 200 steps in one go, against `checkpoint_step` steps, a checkpoint of q, v and
// internal_state(), a fresh integrator restored from it and the remaining steps.
void check_resume(IntegratorKind kind, DtSchedule dt, long checkpoint_step) {
  const long total = 200;
  System uninterrupted = mixed_system();
  auto one_go = make_integrator(kind, uninterrupted.size());
  one_go->prime(uninterrupted.q, uninterrupted.v, uninterrupted.a);
  run_steps(*one_go, uninterrupted, dt, 0, total);

  System first_part = mixed_system();
  auto before = make_integrator(kind, first_part.size());
  before->prime(first_part.q, first_part.v, first_part.a);
  run_steps(*before, first_part, dt, 0, checkpoint_step);
  const std::vector<double> saved_q = first_part.q, saved_v = first_part.v;
  const std::vector<double> saved_state = before->internal_state();
  const StepErrorEstimate saved_error = before->last_error();
  before.reset();

  System resumed = mixed_system();
  resumed.q = saved_q;
  resumed.v = saved_v;
  auto after = make_integrator(kind, resumed.size());
  after->restore_internal_state(saved_state);
  // A resumed run reports the same error estimate as the uninterrupted one would.
  EXPECT_EQ(after->last_error().max_position_correction, saved_error.max_position_correction);
  EXPECT_EQ(after->last_error().max_velocity_correction, saved_error.max_velocity_correction);
  run_steps(*after, resumed, dt, checkpoint_step, total);
  expect_bit_identical(resumed, uninterrupted);
  EXPECT_EQ(after->last_error().max_position_correction,
            one_go->last_error().max_position_correction);
  EXPECT_EQ(after->last_error().max_velocity_correction,
            one_go->last_error().max_velocity_correction);
}

TEST(Checkpoint, ResumedRunIsBitIdentical) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    check_resume(kind, constant_dt, 100);
  }
}

TEST(Checkpoint, ResumedRunIsBitIdenticalFromTheStart) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    check_resume(kind, constant_dt, 0);
  }
}

// Gear's state includes the dt its derivatives are scaled with, so a resumed run rescales
// exactly as the uninterrupted one when dt changes right after the checkpoint.
TEST(Checkpoint, ResumedRunIsBitIdenticalAcrossAChangeOfDt) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    check_resume(kind, dt_changes_at_100, 100);
  }
}

// The internal state is needed: priming afresh from the checkpoint's q and v loses Gear's
// r3..r5 and Verlet's a_old (evaluated at the estimated, not the corrected, velocity).
TEST(Checkpoint, RestartingWithoutTheInternalStateDiffers) {
  for (IntegratorKind kind : kBoth) {
    SCOPED_TRACE(integrator_name(kind));
    System uninterrupted = mixed_system();
    auto one_go = make_integrator(kind, uninterrupted.size());
    one_go->prime(uninterrupted.q, uninterrupted.v, uninterrupted.a);
    run_steps(*one_go, uninterrupted, constant_dt, 0, 200);

    System restarted = mixed_system();
    auto first = make_integrator(kind, restarted.size());
    first->prime(restarted.q, restarted.v, restarted.a);
    run_steps(*first, restarted, constant_dt, 0, 100);
    restarted.update_accelerations();
    auto second = make_integrator(kind, restarted.size());
    second->prime(restarted.q, restarted.v, restarted.a);
    run_steps(*second, restarted, constant_dt, 100, 200);
    // Degree of freedom 0 is damped: its force depends on v.
    EXPECT_NE(restarted.q[0], uninterrupted.q[0]);
    EXPECT_NE(restarted.v[0], uninterrupted.v[0]);
  }
}

// ---- changes of dt -----------------------------------------------------------------------

double error_with_steps(IntegratorKind kind, const Oscillator& o, Start how,
                        const std::vector<double>& steps) {
  System s({o});
  auto integrator = make_integrator(kind, 1);
  start(*integrator, s, how);
  double t = 0.0;
  for (double dt : steps) {
    step(*integrator, s, dt);
    t += dt;
  }
  return state_error(o, s.q[0], s.v[0], t);
}

// Halving dt halfway: without the rescaling the stored r_k would be wrong by factors 2^k and
// the run would be ruined; with it, the run is at least as accurate as the one that keeps the
// coarse dt throughout (measured: about half its error).
TEST(TimeStepChange, GearRescaledAfterHalvingDtStaysAccurate) {
  for (double zeta : {0.0, 0.2}) {
    SCOPED_TRACE(zeta);
    const Oscillator o{.zeta = zeta};
    const long coarse_steps = 200;  // 40 per period over 5 periods
    const double dt = kPeriods / coarse_steps;
    std::vector<double> constant(coarse_steps, dt), halved(coarse_steps / 2, dt);
    halved.insert(halved.end(), coarse_steps, 0.5 * dt);
    for (Start how : {Start::kPrime, Start::kConsistent}) {
      const double error_constant = error_with_steps(kGear, o, how, constant);
      const double error_halved = error_with_steps(kGear, o, how, halved);
      EXPECT_LT(error_halved, error_constant);
    }
  }
}

// dt changing at every step (alternately dt and 0.8 dt): the rescaled Gear still converges, at
// order 4 instead of 5, because its corrector coefficients are those of a constant step
// (measured 4.43, 4.15, 4.04 for zeta = 0; 4.88, 4.67, 4.47 for zeta = 0.2). Verlet stays
// second order.
TEST(TimeStepChange, BothConvergeWhenDtChangesEveryStep) {
  struct Case {
    IntegratorKind kind;
    Start how;
    double min_order, max_order;
  };
  for (const Case& c : {Case{kGear, Start::kConsistent, 3.8, 5.2},
                        Case{kVerlet, Start::kPrime, 1.9, 2.1}}) {
    for (double zeta : {0.0, 0.2}) {
      SCOPED_TRACE(std::string(integrator_name(c.kind)) + ", zeta " + std::to_string(zeta));
      const Oscillator o{.zeta = zeta};
      auto alternating = [&](long pairs) {
        const double dt = kPeriods / static_cast<double>(pairs) / 1.8;
        std::vector<double> steps;
        for (long k = 0; k < pairs; ++k) {
          steps.push_back(dt);
          steps.push_back(0.8 * dt);
        }
        return error_with_steps(c.kind, o, c.how, steps);
      };
      for (long pairs : {100, 200, 400}) {
        SCOPED_TRACE(pairs);
        const double order = std::log2(alternating(pairs) / alternating(2 * pairs));
        EXPECT_GE(order, c.min_order);
        EXPECT_LE(order, c.max_order);
      }
    }
  }
}

}  // namespace
}  // namespace kerf::testing
