// kerf's one Student t table (engine/measure/student_t.h) against the quantile's closed forms
// at 1, 2 and 4 degrees of freedom, and against its Cornish-Fisher expansion where that is
// accurate, so that a mistyped or misread entry, or a wrong interpolation, fails here.
#include "measure/student_t.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace kerf {
namespace {

constexpr double kP = 0.975;

TEST(StudentT, ClosedFormsAtOneTwoAndFourDegreesOfFreedom) {
  // dof 1 (Cauchy): tan(pi (p - 1/2)). dof 2: (2p - 1) / sqrt(2 p (1 - p)).
  // dof 4: with a = 4 p (1 - p), q = cos(acos(sqrt a) / 3) / sqrt a, t = 2 sqrt(q - 1).
  const double a = 4.0 * kP * (1.0 - kP);
  const double q = std::cos(std::acos(std::sqrt(a)) / 3.0) / std::sqrt(a);
  EXPECT_NEAR(student_t_975(1), std::tan(std::numbers::pi * (kP - 0.5)), 1e-6);
  EXPECT_NEAR(student_t_975(2), (2.0 * kP - 1.0) / std::sqrt(2.0 * kP * (1.0 - kP)), 1e-6);
  EXPECT_NEAR(student_t_975(4), 2.0 * std::sqrt(q - 1.0), 1e-6);
}

// Abramowitz & Stegun 26.7.5, four terms: its error is below 1e-6 from 30 degrees of freedom.
double cornish_fisher_975(double v) {
  const double z = 1.959963984540054;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z, z9 = z7 * z * z;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}

TEST(StudentT, BetweenAndBeyondTheEntriesWithin2e5OfTheExpansion) {
  for (int dof = 30; dof <= 20000; ++dof) {
    ASSERT_NEAR(student_t_975(dof), cornish_fisher_975(dof), 2e-5) << dof;
  }
  EXPECT_NEAR(student_t_975(1000000000), 1.959964, 1e-6);
}

TEST(StudentT, FallsWithTheDegreesOfFreedomTowardsTheNormal) {
  for (int dof = 1; dof < 5000; ++dof) {
    ASSERT_GT(student_t_975(dof), student_t_975(dof + 1)) << dof;
    ASSERT_GT(student_t_975(dof), 1.959963) << dof;
  }
}

TEST(StudentT, RefusesFewerThanOneDegreeOfFreedom) {
  EXPECT_THROW(student_t_975(0), std::invalid_argument);
  EXPECT_THROW(student_t_975(-3), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
