// Stepping only the moving degrees of freedom: the runs are found exactly, and an integrator
// restricted to them gives the moving ones bit for bit what the unrestricted one gives, while
// the rest (at rest, zero acceleration) stay exactly where they are.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "integrate/dof_ranges.h"
#include "integrate/integrator.h"

namespace kerf {
namespace {

TEST(DofRanges, AreTheMaximalRunsInOrder) {
  const std::vector<std::uint8_t> moving = {0, 1, 1, 0, 0, 1, 0, 1, 1, 1};
  const DofRanges r = ranges_of(moving);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].begin, 1u);
  EXPECT_EQ(r[0].end, 3u);
  EXPECT_EQ(r[1].begin, 5u);
  EXPECT_EQ(r[1].end, 6u);
  EXPECT_EQ(r[2].begin, 7u);
  EXPECT_EQ(r[2].end, 10u);
  EXPECT_TRUE(ranges_of(std::vector<std::uint8_t>(4, 0)).empty());
  EXPECT_EQ(ranges_of(std::vector<std::uint8_t>(4, 1)).size(), 1u);
}

// Oscillators on dofs 2..4 and 7; the others at rest.
std::vector<double> accelerations(const std::vector<double>& q) {
  std::vector<double> a(q.size(), 0.0);
  for (size_t k : {2u, 3u, 4u, 7u}) a[k] = -(1.0 + 0.3 * static_cast<double>(k)) * q[k];
  return a;
}

void run(IntegratorKind kind, bool restricted, std::vector<double>& q, std::vector<double>& v) {
  q = {0.5, -0.25, 1.0, 0.2, -0.7, 3.0, 0.0, 0.4, 2.0};
  v = {0.0, 0.0, 0.1, -0.3, 0.0, 0.0, 0.0, 0.2, 0.0};
  auto integrator = make_integrator(kind, q.size());
  if (restricted) integrator->restrict_to(ranges_of(std::vector<std::uint8_t>{0, 0, 1, 1, 1, 0, 0, 1, 0}));
  integrator->prime(q, v, accelerations(q));
  for (int step = 0; step < 1000; ++step) {
    integrator->predict(1e-2, q, v);
    const std::vector<double> a = accelerations(q);
    integrator->correct(1e-2, a, q, v);
  }
}

TEST(DofRanges, ARestrictedIntegratorMovesTheMoversAlikeAndLeavesTheRestExactly) {
  for (IntegratorKind kind : {IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet}) {
    SCOPED_TRACE(std::string(integrator_name(kind)));
    std::vector<double> q_all, v_all, q_some, v_some;
    run(kind, false, q_all, v_all);
    run(kind, true, q_some, v_some);
    EXPECT_EQ(q_some, q_all);
    EXPECT_EQ(v_some, v_all);
    EXPECT_EQ(q_some[5], 3.0);  // untouched
    EXPECT_NE(q_some[2], 1.0);  // moved
  }
}

}  // namespace
}  // namespace kerf
