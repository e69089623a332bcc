// The standard normal quantile against reference values and as the inverse of the CDF.
// Reference values: 60-digit root finding on mpmath's erfc (in log space for the tails),
// rounded to 17 digits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scene/standard_normal.h"

namespace kerf {
namespace {

// Accuracy asked of the quantile: 1e-12 relative for |z| > 1, absolute below.
double tolerance(double z) { return 1e-12 * std::max(1.0, std::abs(z)); }

TEST(StandardNormal, QuantileMatchesReferenceValues) {
  struct Case {
    double p, z;
  };
  const Case cases[] = {
      {0.975, 1.9599639845400542},   {0.025, -1.9599639845400542}, {0.95, 1.6448536269514727},
      {0.99, 2.3263478740408411},    {0.999, 3.0902323061678135},  {0.001, -3.0902323061678135},
      {0.97, 1.8807936081512509},    {0.06, -1.5547735945968535},  {0.3, -0.52440051270804078},
      {0.02425, -1.9729610513118849},  // Acklam's region boundary
      {1e-10, -6.3613409024040562},  {1e-20, -9.2623400897984076}, {1e-300, -37.047096299361199},
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(standard_normal_quantile(c.p), c.z, tolerance(c.z)) << "p = " << c.p;
  }
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
}

TEST(StandardNormal, CdfMatchesReferenceValues) {
  EXPECT_EQ(standard_normal_cdf(0.0), 0.5);
  EXPECT_NEAR(standard_normal_cdf(1.9599639845400542), 0.975, 1e-15);
  EXPECT_NEAR(standard_normal_cdf(-6.3613409024040562), 1e-10, 1e-10 * 1e-13);
}

TEST(StandardNormal, QuantileInvertsCdfOverTheWholeRange) {
  // p on a log grid from 1e-300 to 0.5 and a linear grid on (0, 1). The lower half is checked
  // relative to p, the upper half relative to 1 - p through Phi(-z) = 1 - p: that is the
  // precision a double p carries there.
  double worst = 0.0;
  auto check = [&](double p) {
    const double z = standard_normal_quantile(p);
    const double error = p <= 0.5 ? std::abs(standard_normal_cdf(z) - p) / p
                                  : std::abs(standard_normal_cdf(-z) - (1.0 - p)) / (1.0 - p);
    worst = std::max(worst, error);
    EXPECT_LE(error, 1e-12) << "p = " << p;
  };
  for (double e = -300.0; e <= std::log10(0.5); e += 0.05) check(std::pow(10.0, e));
  for (int i = 1; i < 10000; ++i) check(i / 10000.0);
  std::printf("[ measured ] worst relative |Phi(z(p)) - p|: %.3g\n", worst);
}

TEST(StandardNormal, CdfThenQuantileReturnsZInTheLowerTail) {
  // z -> Phi(z) -> z is well conditioned for z <= 0 (the CDF keeps relative precision there);
  // for large positive z, Phi(z) rounds to 1 and no inverse could recover z.
  for (double z = -37.0; z <= 0.5; z += 0.01) {
    EXPECT_NEAR(standard_normal_quantile(standard_normal_cdf(z)), z, tolerance(z)) << "z = " << z;
  }
}

TEST(StandardNormal, UpperHalfIsTheLowerHalfReflected) {
  for (double p = 0.5; p < 1.0; p += 0.0137) {
    EXPECT_EQ(standard_normal_quantile(p), -standard_normal_quantile(1.0 - p)) << p;
  }
}

}  // namespace
}  // namespace kerf
