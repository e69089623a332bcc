// The FEPA grit table and the lognormal fit of docs/model.md section 5, against Table 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/grit.h"

namespace kerf {
namespace {

struct Expected {
  const char* name;
  double ds3, ds50, ds94;
  double paper_mu, paper_sigma;      // Liedke & Kuna (2013), Table 1
  double stated_mu, stated_sigma;    // docs/model.md: what the anchored fit gives, rounded
};
constexpr Expected kExpected[] = {
    {"F400", 32, 17.3, 8, 2.84, 0.43, 2.85, 0.40},
    {"F500", 25, 12.8, 5, 2.53, 0.49, 2.55, 0.46},
    {"F600", 19, 9.3, 3, 2.22, 0.51, 2.23, 0.52},
    {"F800", 14, 6.5, 2, 1.86, 0.56, 1.87, 0.55},
};

// The fit derived here independently of the program: mu = ln ds50, and sigma minimising
// (ln ds3 - mu - sigma z97)^2 + (ln ds94 - mu - sigma z06)^2, i.e.
// sigma = (z97 (ln ds3 - mu) + z06 (ln ds94 - mu)) / (z97^2 + z06^2), with the quantiles
// taken from a 50-digit reference (not from the program's quantile).
constexpr double kZ97 = 1.8807936081512509;
constexpr double kZ06 = -1.5547735945968535;

LognormalSize derived_fit(const Expected& e) {
  const double mu = std::log(e.ds50);
  const double sigma = (kZ97 * (std::log(e.ds3) - mu) + kZ06 * (std::log(e.ds94) - mu)) /
                       (kZ97 * kZ97 + kZ06 * kZ06);
  return {mu, sigma};
}

TEST(GritTable, HoldsTheFourFepaGritsOfTable1) {
  ASSERT_EQ(fepa_grits().size(), 4u);
  for (const Expected& e : kExpected) {
    const std::optional<Grit> g = find_grit(e.name);
    ASSERT_TRUE(g.has_value()) << e.name;
    EXPECT_EQ(g->name, e.name);
    EXPECT_EQ(g->sizes.ds3_um, e.ds3);
    EXPECT_EQ(g->sizes.ds50_um, e.ds50);
    EXPECT_EQ(g->sizes.ds94_um, e.ds94);
  }
  EXPECT_EQ(known_grit_names(), "F400, F500, F600, F800");
}

TEST(GritTable, LookupIgnoresCaseAndReportsUnknownNames) {
  ASSERT_TRUE(find_grit("f600").has_value());
  EXPECT_EQ(find_grit("f600")->name, "F600");
  EXPECT_FALSE(find_grit("F1000").has_value());
  EXPECT_FALSE(find_grit("").has_value());
  EXPECT_FALSE(find_grit("F40").has_value());
}

TEST(LognormalFit, DerivedFitMatchesTheTabulatedValues) {
  // Checks docs/model.md itself, with no program code involved.
  for (const Expected& e : kExpected) {
    const LognormalSize d = derived_fit(e);
    EXPECT_NEAR(d.mu, e.stated_mu, 0.01) << e.name;
    EXPECT_NEAR(d.sigma, e.stated_sigma, 0.01) << e.name;
  }
}

TEST(LognormalFit, ProgramImplementsTheDerivedFit) {
  for (const Expected& e : kExpected) {
    const LognormalSize d = derived_fit(e);
    const LognormalSize fit = fit_lognormal(require_grit(e.name).sizes);
    EXPECT_NEAR(fit.mu, d.mu, 1e-12) << e.name;
    EXPECT_NEAR(fit.sigma, d.sigma, 1e-12) << e.name;
  }
}

TEST(LognormalFit, ReproducesTable1WithinFiveHundredths) {
  for (const Expected& e : kExpected) {
    const LognormalSize fit = fit_lognormal(require_grit(e.name).sizes);
    std::printf("[ measured ] %s: mu %.4f (paper %.2f, diff %+.4f), sigma %.4f (paper %.2f, diff %+.4f)\n",
                e.name, fit.mu, e.paper_mu, fit.mu - e.paper_mu, fit.sigma, e.paper_sigma,
                fit.sigma - e.paper_sigma);
    // The compromise of docs/model.md ("no single sigma meets both tails"), for the record.
    std::printf("[ measured ] %s: fitted fraction finer than ds3 %.4f (FEPA 0.97), than ds94 %.4f (FEPA 0.06)\n",
                e.name, lognormal_cdf(fit, e.ds3), lognormal_cdf(fit, e.ds94));
    EXPECT_NEAR(fit.mu, e.paper_mu, 0.05) << e.name;
    EXPECT_NEAR(fit.sigma, e.paper_sigma, 0.05) << e.name;
  }
}

TEST(LognormalFit, UserSizesAndUserParametersAreAccepted) {
  // A user's ds-values for a table grit give the table's fit; other grits fit the same way.
  const LognormalSize a = fit_lognormal(25.0, 12.8, 5.0);
  const LognormalSize b = fit_lognormal(require_grit("F500").sizes);
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.sigma, b.sigma);
  const LognormalSize c = fit_lognormal(60.0, 30.0, 15.0);
  EXPECT_NEAR(c.mu, std::log(30.0), 1e-15);
  EXPECT_GT(c.sigma, 0.0);
  const LognormalSize u = lognormal_size(2.5, 0.45);
  EXPECT_EQ(u.mu, 2.5);
  EXPECT_EQ(u.sigma, 0.45);
}

TEST(LognormalFit, CdfIsOneHalfAtTheMedianAndMonotone) {
  const LognormalSize f = fit_lognormal(require_grit("F400").sizes);
  EXPECT_NEAR(lognormal_cdf(f, 17.3), 0.5, 1e-15);
  EXPECT_EQ(lognormal_cdf(f, 0.0), 0.0);
  EXPECT_LT(lognormal_cdf(f, 8.0), lognormal_cdf(f, 17.3));
  EXPECT_LT(lognormal_cdf(f, 17.3), lognormal_cdf(f, 32.0));
}

}  // namespace
}  // namespace kerf
