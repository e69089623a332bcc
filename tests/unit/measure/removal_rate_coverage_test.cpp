// Does the removal rate's error bar mean what it says? 1000 synthetic staircase curves with a
// known mean rate (staircase.h: Poisson events of rate 2e6 /s, exponential steps of mean
// 3 nm, 1 ms, ~2000 events per curve, 16000 samples, so 62 batches of 256 samples and ~32
// events per batch), each estimated alone; we count how often estimate +- 1.96 se covers the
// true rate lambda * a.
//
// Bounds: if the interval were exactly 95 %, the number of covering curves out of n = 1000
// would be binomial, with sd sqrt(0.95 * 0.05 / 1000) = 0.69 %; [0.93, 0.97] is +-2.9 sd
// (a correct estimator fails it with probability 0.3 %). With the normal factor 1.96 and only
// k = 62 batches, the coverage of mean +- 1.96 se is that of Student t with 61 degrees of
// freedom, 94.55 %, still 2.2 sd inside the lower bound; the Student t half-width restores
// 95 %. A batch-means error that ignored a real correlation, or a too-small se by as little as
// 10 % (coverage ~92 %), falls out.
//
// The same curves show why batch means are needed: the naive OLS standard error treats the
// residuals about the line as independent, but a staircase's residuals are a random walk's
// (a removal never comes back), correlated over the whole run; its "95 %" interval covers far
// less often (asserted below 0.8; measured 0.9 %). The naive error also shrinks as
// 1 / sqrt(samples) when the cadence is refined, while the real uncertainty does not: here it
// is ~160 times too small.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "measure/removal_rate.h"
#include "staircase.h"

namespace kerf {
namespace {

constexpr int kCurves = 1000;
constexpr std::uint64_t kSeed = 20130077;

struct Coverage {
  int batch_means_196 = 0;   // |rr - truth| <= 1.96 se (batch means)
  int batch_means_t = 0;     // |rr - truth| <= t_{0.975, k-1} se
  int ols_196 = 0;           // |rr - truth| <= 1.96 se_naive (OLS)
  double sum_rate = 0.0;
  double sum_rate2 = 0.0;
  double sum_se2 = 0.0;      // of batch means
  double sum_ols_se2 = 0.0;
  int min_batches = 1 << 30;
  int max_batches = 0;
  std::int64_t events = 0;
};

Coverage measure(const testing::Staircase& s) {
  std::mt19937_64 rng(kSeed);
  Coverage c;
  const double truth = s.true_rate();
  for (int curve = 0; curve < kCurves; ++curve) {
    RemovalRateEstimator estimator;
    c.events += testing::generate_staircase(s, rng, [&](double t, double y) {
      estimator.add(t, y);
    });
    const RemovalRateEstimate bm = estimator.batch_means();
    const RemovalRateEstimate ols = estimator.ordinary_least_squares();
    const double error = std::abs(bm.rate_m_per_s - truth);
    c.batch_means_196 += error <= 1.96 * bm.standard_error_m_per_s;
    c.batch_means_t += error <= bm.half_width_95_m_per_s;
    c.ols_196 += std::abs(ols.rate_m_per_s - truth) <= 1.96 * ols.standard_error_m_per_s;
    c.sum_rate += bm.rate_m_per_s;
    c.sum_rate2 += bm.rate_m_per_s * bm.rate_m_per_s;
    c.sum_se2 += bm.standard_error_m_per_s * bm.standard_error_m_per_s;
    c.sum_ols_se2 += ols.standard_error_m_per_s * ols.standard_error_m_per_s;
    c.min_batches = std::min(c.min_batches, bm.effective_batches);
    c.max_batches = std::max(c.max_batches, bm.effective_batches);
  }
  return c;
}

TEST(RemovalRateCoverage, BatchMeansIntervalCoversTheTrueRateAsOftenAsItClaims) {
  const testing::Staircase s;
  const Coverage c = measure(s);
  const double truth = s.true_rate();
  const double bm = static_cast<double>(c.batch_means_196) / kCurves;
  const double bm_t = static_cast<double>(c.batch_means_t) / kCurves;
  const double ols = static_cast<double>(c.ols_196) / kCurves;
  const double mean = c.sum_rate / kCurves;
  const double spread = std::sqrt((c.sum_rate2 - kCurves * mean * mean) / (kCurves - 1));
  const double rms_se = std::sqrt(c.sum_se2 / kCurves);
  const double rms_ols_se = std::sqrt(c.sum_ols_se2 / kCurves);
  std::printf("[ measured ] %d curves, %.0f events each on average, %d-%d batches\n", kCurves,
              static_cast<double>(c.events) / kCurves, c.min_batches, c.max_batches);
  std::printf("[ measured ] coverage: batch means +-1.96 se %.3f, +-t se %.3f, naive OLS %.3f\n",
              bm, bm_t, ols);
  std::printf("[ measured ] true rate %.6g m/s; mean estimate %.6g; spread of estimates %.4g; "
              "rms batch-means se %.4g (ratio %.3f); rms naive OLS se %.4g (ratio %.3f)\n",
              truth, mean, spread, rms_se, rms_se / spread, rms_ols_se, rms_ols_se / spread);

  EXPECT_EQ(c.min_batches, 62);
  EXPECT_EQ(c.max_batches, 62);
  EXPECT_GE(bm, 0.93);
  EXPECT_LE(bm, 0.97);
  EXPECT_GE(bm_t, 0.93);
  EXPECT_LE(bm_t, 0.97);
  // Unbiased: the mean of 1000 estimates within 4 standard errors of the mean.
  EXPECT_NEAR(mean, truth, 4.0 * spread / std::sqrt(static_cast<double>(kCurves)));
  // Calibrated: the typical reported se matches the actual spread of the estimates. The
  // sample sd of 1000 estimates is itself uncertain by ~sqrt(1 / 2000) = 2.2 %; +-10 % is
  // ~4.5 sd of that.
  EXPECT_NEAR(rms_se / spread, 1.0, 0.10);
  // The naive OLS error on the same curves: it under-covers badly and is several times too
  // small. This is why the batch-means error is the one reported.
  EXPECT_LT(ols, 0.8);
  EXPECT_LT(rms_ols_se / spread, 0.5);
}

}  // namespace
}  // namespace kerf
