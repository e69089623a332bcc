// The stiff and extreme cases: each runs stably or is stopped by the guard, as it must; and
// when the guard suggests a time step, that step is stable.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cases/stress_cases.h"

namespace kerf {
namespace {

class StressCaseTest : public ::testing::TestWithParam<StressCase> {};

TEST_P(StressCaseTest, RunsStablyOrStopsAtOnceWithANamedCause) {
  const StressCase& c = GetParam();
  const StressOutcome o = run_stress_case(c);
  ASSERT_EQ(o.stopped, c.expect_stop) << o.message;
  if (!o.stopped) {
    EXPECT_EQ(o.steps, c.steps);
    // No body passed through another: overlaps stayed below 1 % of the smaller body, far
    // below the guard's limit (docs/engine.md "Stiff and extreme cases" states these numbers).
    EXPECT_LT(o.max_overlap_fraction, 0.01);
    // Energy stayed accounted for. Near Verlet's stability limit the step error is large but
    // bounded (the modified energy is conserved); elsewhere it is small.
    const double bound = c.name == "dt below the limit" ? 1.0 : 2e-3;
    EXPECT_LT(std::abs(o.relative_residual), bound);
    return;
  }
  // Stopped: the message names the bodies, the quantity and what to do, and soon.
  EXPECT_NE(o.message.find("bod"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find(o.quantity == "overlap" ? "overlap" : "energy"), std::string::npos) << o.message;
  EXPECT_LE(o.steps, 192) << "the guard must stop within three energy checks";
  if (o.steps == 0) {
    EXPECT_NE(o.message.find("initial state"), std::string::npos) << o.message;
    return;
  }
  // The suggested step runs the same case stably.
  ASSERT_GT(o.stable_dt, 0.0);
  ASSERT_LT(o.stable_dt, o.dt);
  StressCase retry = c;
  retry.options.time_step = o.stable_dt;
  const StressOutcome again = run_stress_case(retry);
  EXPECT_FALSE(again.stopped) << again.message;
}

INSTANTIATE_TEST_SUITE_P(AllCases, StressCaseTest, ::testing::ValuesIn(make_stress_cases()),
                         [](const auto& p) {
                           std::string name;
                           for (char ch : p.param.name) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return name;
                         });

TEST(StabilityGuard, NonFiniteInputIsRefusedBeforeTheRun) {
  std::vector<StressCase> cases = make_stress_cases();
  StressCase c = cases.front();
  c.bodies.back().velocity.x = std::nan("");
  EXPECT_THROW(World(c.bodies, c.options), std::invalid_argument);
}

TEST(StabilityGuard, ABodyFasterThanTheSkinPerStepIsStopped) {
  // 12.8 um grain at 2000 m/s with dt = 1e-9 s moves 2 um per step, far beyond the skin.
  std::vector<StressCase> cases = make_stress_cases();
  StressCase c = cases[2];  // the impact: a square and a wall
  c.bodies[0].velocity = {0.0, -2000.0};
  c.options.time_step = 1e-9;
  const StressOutcome o = run_stress_case(c);
  ASSERT_TRUE(o.stopped);
  EXPECT_EQ(o.quantity, "tunnelling");
  EXPECT_NE(o.message.find("square"), std::string::npos) << o.message;
  EXPECT_LT(o.stable_dt, 1e-9);
}

}  // namespace
}  // namespace kerf
