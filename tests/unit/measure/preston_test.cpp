// The Preston coefficient kp = rr / (p0 v) and its propagated error, on hand-computed numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "measure/preston.h"

namespace kerf {
namespace {

TEST(Preston, KnownNumbers) {
  // The paper's kp ~ 50 um^2/N: at p0 = 1e5 Pa and v = 10 m/s that is rr = 5e-11 * 1e6
  // = 5e-5 m/s. With se(rr) = 5e-6 m/s (10 %), se(kp) = 5e-12 m^2/N.
  const PrestonCoefficient kp = preston_coefficient(5e-5, 5e-6, 1e5, 10.0);
  EXPECT_NEAR(kp.value_m2_per_N, 5e-11, 1e-25);
  EXPECT_NEAR(kp.value_um2_per_N(), 50.0, 1e-12);
  EXPECT_NEAR(kp.standard_error_m2_per_N, 5e-12, 1e-26);
  EXPECT_NEAR(kp.standard_error_um2_per_N(), 5.0, 1e-12);
  EXPECT_NEAR(kp.relative_error, 0.1, 1e-14);
}

TEST(Preston, ErrorsOfPressureAndSpeedAddInQuadrature) {
  // rr = 2e-5 +- 1e-6 m/s (5 %), p0 = 2e5 Pa +- 3 %, v = 4 m/s +- 4 %:
  // kp = 2e-5 / 8e5 = 2.5e-11 m^2/N, relative error sqrt(0.05^2 + 0.03^2 + 0.04^2)
  // = sqrt(0.005) = 0.0707107.
  const PrestonCoefficient kp = preston_coefficient(2e-5, 1e-6, 2e5, 4.0, 0.03, 0.04);
  EXPECT_NEAR(kp.value_m2_per_N, 2.5e-11, 1e-25);
  EXPECT_NEAR(kp.relative_error, std::sqrt(0.005), 1e-14);
  EXPECT_NEAR(kp.standard_error_m2_per_N, 2.5e-11 * std::sqrt(0.005), 1e-25);
}

TEST(Preston, NoRemovalKeepsAFiniteError) {
  // rr = 0 +- 1e-7 m/s: kp = 0 +- 1e-7 / (1e5 * 10) = 1e-13 m^2/N, even with input errors.
  const PrestonCoefficient kp = preston_coefficient(0.0, 1e-7, 1e5, 10.0, 0.1, 0.1);
  EXPECT_EQ(kp.value_m2_per_N, 0.0);
  EXPECT_NEAR(kp.standard_error_m2_per_N, 1e-13, 1e-27);
  EXPECT_TRUE(std::isinf(kp.relative_error));
}

TEST(Preston, FromARemovalRateEstimate) {
  RemovalRateEstimate rr;
  rr.rate_m_per_s = 3e-5;
  rr.standard_error_m_per_s = 6e-6;
  const PrestonCoefficient kp = preston_coefficient(rr, 1.5e5, 20.0);
  EXPECT_NEAR(kp.value_m2_per_N, 1e-11, 1e-25);
  EXPECT_NEAR(kp.standard_error_m2_per_N, 2e-12, 1e-26);
  EXPECT_NEAR(kp.relative_error, 0.2, 1e-14);
  // An estimate without an error (too few batches) propagates NaN, not a made-up number.
  rr.standard_error_m_per_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(preston_coefficient(rr, 1.5e5, 20.0).standard_error_m2_per_N));
}

TEST(Preston, RefusesImpossibleInput) {
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, -1e5, 10.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 1e5, 0.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 1e5, -10.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 1e5, INFINITY), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, -1e-6, 1e5, 10.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 1e5, 10.0, -0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(preston_coefficient(1e-5, 1e-6, 1e5, 10.0, 0.0, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
