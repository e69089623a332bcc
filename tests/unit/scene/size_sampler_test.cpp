// Sizes drawn from the fitted lognormal: their distribution, and their determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "scene/grit.h"
#include "scene/size_sampler.h"
#include "scene/unit_uniform.h"

namespace kerf {
namespace {

constexpr int kSamples = 100000;
constexpr std::uint64_t kSeed = 20130101;

TEST(SizeSampler, KolmogorovSmirnovAgainstTheFittedLognormal) {
  // One seed per grit: the KS statistic is invariant under the monotone map from u to d, so
  // with a shared seed all four grits would repeat one test of the same uniforms.
  std::uint64_t seed = kSeed;
  for (const Grit& grit : fepa_grits()) {
    const LognormalSize fit = fit_lognormal(grit.sizes);
    std::mt19937_64 rng(seed++);
    std::vector<double> d_um = draw_sizes_m(fit, kSamples, rng);
    for (double& d : d_um) d *= 1e6;
    std::sort(d_um.begin(), d_um.end());
    // Two-sided KS statistic: the largest gap between the empirical CDF (a step from i/n to
    // (i+1)/n at the i-th sorted sample) and the lognormal CDF.
    double ks = 0.0;
    const double n = kSamples;
    for (int i = 0; i < kSamples; ++i) {
      const double f = lognormal_cdf(fit, d_um[i]);
      ks = std::max({ks, f - i / n, (i + 1) / n - f});
    }
    const double critical = 1.63 / std::sqrt(n);  // 1 % level
    std::printf("[ measured ] %s: KS statistic %.5f (1 %% critical value %.5f), n = %d\n",
                std::string(grit.name).c_str(), ks, critical, kSamples);
    EXPECT_LT(ks, critical) << grit.name;
  }
}

TEST(SizeSampler, MeanAndVarianceOfLogSizeMatchMuAndSigma) {
  const LognormalSize fit = fit_lognormal(require_grit("F500").sizes);
  std::mt19937_64 rng(kSeed + 1);
  const std::vector<double> d_m = draw_sizes_m(fit, kSamples, rng);
  double sum = 0.0;
  for (double d : d_m) sum += std::log(d * 1e6);
  const double mean = sum / kSamples;
  double ss = 0.0;
  for (double d : d_m) ss += (std::log(d * 1e6) - mean) * (std::log(d * 1e6) - mean);
  const double variance = ss / (kSamples - 1);
  // Standard errors of a normal sample's mean and variance.
  const double se_mean = fit.sigma / std::sqrt(double(kSamples));
  const double se_variance = fit.sigma * fit.sigma * std::sqrt(2.0 / (kSamples - 1));
  std::printf("[ measured ] F500 ln d: mean %.5f (mu %.5f, %.2f SE), variance %.5f (sigma^2 %.5f, %.2f SE)\n",
              mean, fit.mu, (mean - fit.mu) / se_mean, variance, fit.sigma * fit.sigma,
              (variance - fit.sigma * fit.sigma) / se_variance);
  EXPECT_NEAR(mean, fit.mu, 4.0 * se_mean);
  EXPECT_NEAR(variance, fit.sigma * fit.sigma, 4.0 * se_variance);
}

TEST(SizeSampler, SameSeedSameSizesDifferentSeedDifferentSizes) {
  const LognormalSize fit = fit_lognormal(require_grit("F800").sizes);
  std::mt19937_64 a(7), b(7), c(8);
  const std::vector<double> sa = draw_sizes_m(fit, 1000, a);
  const std::vector<double> sb = draw_sizes_m(fit, 1000, b);
  const std::vector<double> sc = draw_sizes_m(fit, 1000, c);
  EXPECT_EQ(sa, sb);
  EXPECT_NE(sa, sc);
  for (double d : sa) EXPECT_TRUE(std::isfinite(d) && d > 0.0);
}

// Truncated to the grit's range (F500: ds94 / 2 = 2.5 um to 1.3 ds3 = 32.5 um): every size
// inside it, and their distribution the truncated lognormal, (F(d) - F(min)) / (F(max) - F(min)).
TEST(SizeSampler, TruncatedDrawsFollowTheTruncatedLognormal) {
  const Grit grit = require_grit("F800");  // the widest: sigma 0.56, range 1 to 18.2 um
  const LognormalSize fit = fit_lognormal(grit.sizes);
  const SizeRange range{0.5 * grit.sizes.ds94_um, 1.3 * grit.sizes.ds3_um};
  std::mt19937_64 rng(kSeed);
  std::vector<double> d_um = draw_sizes_m(fit, kSamples, rng, range);
  for (double& d : d_um) d *= 1e6;
  std::sort(d_um.begin(), d_um.end());
  EXPECT_GE(d_um.front(), range.min_um);
  EXPECT_LE(d_um.back(), range.max_um);
  const double lo = lognormal_cdf(fit, range.min_um), hi = lognormal_cdf(fit, range.max_um);
  double ks = 0.0;
  const double n = kSamples;
  for (int i = 0; i < kSamples; ++i) {
    const double f = (lognormal_cdf(fit, d_um[i]) - lo) / (hi - lo);
    ks = std::max({ks, f - i / n, (i + 1) / n - f});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(n));
  // What the untruncated draw puts outside the range (F800: 0.7 % below 1 um).
  EXPECT_GT(lo + (1.0 - hi), 0.005);
}

// The whole range maps u onto itself: the untruncated draw is the same, bit for bit.
TEST(SizeSampler, AnUnboundedRangeIsTheUntruncatedDraw) {
  const LognormalSize fit = fit_lognormal(require_grit("F500").sizes);
  std::mt19937_64 a(kSeed), b(kSeed);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(draw_size_m(fit, a), draw_size_m(fit, b, SizeRange{}));
  std::mt19937_64 c(kSeed);
  EXPECT_THROW(draw_sizes_m(fit, 3, c, SizeRange{40.0, 20.0}), std::invalid_argument);
  EXPECT_THROW(draw_sizes_m(fit, 3, c, SizeRange{1000.0, 2000.0}), std::invalid_argument);
}

TEST(UnitUniform, IsBuiltFromTheStandardisedEngineOutputs) {
  // mt19937_64's outputs are fixed by the standard (its first for the default seed is
  // 14514284786278117030), so these doubles are the same with every standard library.
  std::mt19937_64 rng;  // default seed 5489
  const double u = uniform_open01(rng);
  EXPECT_EQ(u, (double(14514284786278117030ULL >> 12) + 0.5) * 0x1.0p-52);
  // The extremes stay strictly inside (0, 1).
  EXPECT_GT((0.0 + 0.5) * 0x1.0p-52, 0.0);
  EXPECT_LT((double((~0ULL) >> 12) + 0.5) * 0x1.0p-52, 1.0);
}

}  // namespace
}  // namespace kerf
