// The removal-rate accumulator: exact on a straight line, bounded in memory, and equal to the
// direct least-squares sums it replaces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "measure/removal_rate.h"
#include "measure/student_t.h"
#include "staircase.h"

namespace kerf {
namespace {

// No heap: the batches live in a fixed array inside the object, so its memory is sizeof
// whatever the number of samples (a std::vector member would make this fail).
static_assert(std::is_trivially_copyable_v<RemovalRateEstimator>);
static_assert(sizeof(RemovalRateEstimator) < 8192);  // 64 batches of 64 bytes, and the rest

// Two-pass least squares, written out independently of LeastSquaresSums.
struct DirectFit {
  double slope = 0.0;
  double naive_se = 0.0;
};
DirectFit direct_fit(const std::vector<double>& t, const std::vector<double>& y, size_t begin,
                     size_t end) {
  const double n = static_cast<double>(end - begin);
  double mt = 0.0, my = 0.0;
  for (size_t i = begin; i < end; ++i) {
    mt += t[i];
    my += y[i];
  }
  mt /= n;
  my /= n;
  double stt = 0.0, sty = 0.0;
  for (size_t i = begin; i < end; ++i) {
    stt += (t[i] - mt) * (t[i] - mt);
    sty += (t[i] - mt) * (y[i] - my);
  }
  DirectFit f;
  f.slope = sty / stt;
  double rss = 0.0;
  for (size_t i = begin; i < end; ++i) {
    const double r = y[i] - my - f.slope * (t[i] - mt);
    rss += r * r;
  }
  f.naive_se = std::sqrt(rss / (n - 2.0) / stt);
  return f;
}

TEST(RemovalRate, StraightLineGivesTheExactSlopeAndNoError) {
  // A surface receding at 6 mm/s from y = 100 um, sampled every 0.1 us.
  const double rate = 6e-3;
  RemovalRateEstimator estimator;
  for (int i = 0; i < 100000; ++i) {
    const double t = 1e-7 * i;
    estimator.add(t, 1e-4 - rate * t);
  }
  const RemovalRateEstimate bm = estimator.batch_means();
  const RemovalRateEstimate ols = estimator.ordinary_least_squares();
  EXPECT_NEAR(bm.rate_m_per_s, rate, 1e-12 * rate);
  EXPECT_NEAR(ols.rate_m_per_s, rate, 1e-12 * rate);
  EXPECT_LT(bm.standard_error_m_per_s, 1e-12 * rate);
  EXPECT_LT(bm.relative_error, 1e-12);
  // sqrt of a residual sum that is rounding only: ~sqrt(eps / n) of the rate.
  EXPECT_LT(ols.standard_error_m_per_s, 1e-9 * rate);
  EXPECT_GE(bm.effective_batches, 32);
  EXPECT_LE(bm.effective_batches, 64);
  EXPECT_TRUE(bm.has_error());
}

TEST(RemovalRate, MemoryStaysBoundedForTenMillionSamples) {
  const double rate = 6e-3;
  const std::int64_t n = 10'000'000;
  RemovalRateEstimator estimator;
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = 1e-10 * static_cast<double>(i);
    estimator.add(t, 1e-4 - rate * t);
    // The invariant behind the bound: never more than max_batches full batches, and after
    // the first merge never fewer than half as many.
    if (estimator.full_batches() > estimator.max_batches()) {
      FAIL() << "too many batches at " << i;
    }
  }
  EXPECT_EQ(estimator.samples(), n);
  EXPECT_GE(estimator.full_batches(), 32);
  EXPECT_LE(estimator.full_batches(), 64);
  // 10^7 = 38 * 2^18 + 38528: 32 batches of 2^18 after the last merge (at 2^23 samples).
  EXPECT_EQ(estimator.batch_size(), std::int64_t{1} << 18);
  EXPECT_EQ(estimator.full_batches(), 38);
  EXPECT_EQ(estimator.partial_batch_samples(), n - 38 * (std::int64_t{1} << 18));
  const RemovalRateEstimate bm = estimator.batch_means();
  const RemovalRateEstimate ols = estimator.ordinary_least_squares();
  std::printf("[ measured ] 1e7 samples: %d batches of %lld, rate relative error %.2e (batch "
              "means), %.2e (OLS); sizeof(RemovalRateEstimator) = %zu bytes\n",
              bm.effective_batches, static_cast<long long>(estimator.batch_size()),
              std::abs(bm.rate_m_per_s / rate - 1.0), std::abs(ols.rate_m_per_s / rate - 1.0),
              sizeof(RemovalRateEstimator));
  EXPECT_NEAR(bm.rate_m_per_s, rate, 1e-12 * rate);
  EXPECT_NEAR(ols.rate_m_per_s, rate, 1e-12 * rate);
  EXPECT_LT(bm.standard_error_m_per_s, 1e-12 * rate);
  EXPECT_EQ(bm.samples, 38 * (std::int64_t{1} << 18));
  EXPECT_EQ(ols.samples, n);
}

TEST(RemovalRate, EqualsDirectLeastSquaresOnASmallCase) {
  // 3001 samples of a staircase: batches of 64 after the merges at 128, ..., 2048 samples.
  testing::Staircase s;
  s.samples = 3001;
  std::mt19937_64 rng(7);
  std::vector<double> t, y;
  RemovalRateEstimator estimator;
  testing::generate_staircase(s, rng, [&](double ti, double yi) {
    t.push_back(ti);
    y.push_back(yi);
    estimator.add(ti, yi);
  });
  ASSERT_EQ(estimator.batch_size(), 64);
  ASSERT_EQ(estimator.full_batches(), 46);  // 3001 = 46 * 64 + 57
  ASSERT_EQ(estimator.partial_batch_samples(), 57);

  const DirectFit all = direct_fit(t, y, 0, t.size());
  const RemovalRateEstimate ols = estimator.ordinary_least_squares();
  EXPECT_NEAR(ols.rate_m_per_s, -all.slope, 1e-12 * std::abs(all.slope));
  EXPECT_NEAR(ols.standard_error_m_per_s, all.naive_se, 1e-9 * all.naive_se);

  // Batch means: the mean and the sd of the slopes fitted to each block of 64 samples.
  const int k = 46;
  std::vector<double> slopes;
  for (int j = 0; j < k; ++j) slopes.push_back(-direct_fit(t, y, 64 * j, 64 * (j + 1)).slope);
  double mean = 0.0;
  for (double b : slopes) mean += b;
  mean /= k;
  double ss = 0.0, lag1 = 0.0;
  for (int j = 0; j < k; ++j) {
    ss += (slopes[j] - mean) * (slopes[j] - mean);
    if (j > 0) lag1 += (slopes[j] - mean) * (slopes[j - 1] - mean);
  }
  const double se = std::sqrt(ss / (k - 1) / k);
  const RemovalRateEstimate bm = estimator.batch_means();
  EXPECT_EQ(bm.effective_batches, k);
  EXPECT_EQ(bm.samples, 64 * k);
  EXPECT_NEAR(bm.rate_m_per_s, mean, 1e-12 * std::abs(mean));
  EXPECT_NEAR(bm.standard_error_m_per_s, se, 1e-10 * se);
  EXPECT_NEAR(bm.half_width_95_m_per_s, student_t_975(k - 1) * se, 1e-10 * se);
  EXPECT_NEAR(bm.lag1_autocorrelation, lag1 / ss, 1e-9);
  EXPECT_NEAR(bm.relative_error, se / mean, 1e-10 * se / mean);
}

TEST(RemovalRate, SignIsPositiveWhenTheSurfaceGoesDown) {
  RemovalRateEstimator down, up;
  for (int i = 0; i < 1000; ++i) {
    down.add(i, -2.0 * i);
    up.add(i, 2.0 * i);
  }
  EXPECT_NEAR(down.batch_means().rate_m_per_s, 2.0, 1e-12);
  EXPECT_NEAR(up.batch_means().rate_m_per_s, -2.0, 1e-12);
}

TEST(RemovalRate, TooFewSamplesGiveNoError) {
  RemovalRateEstimator estimator;
  EXPECT_TRUE(std::isnan(estimator.batch_means().rate_m_per_s));
  EXPECT_FALSE(estimator.batch_means().has_error());
  estimator.add(0.0, 0.0);
  estimator.add(1.0, -1.0);
  const RemovalRateEstimate one = estimator.batch_means();
  EXPECT_EQ(one.effective_batches, 1);
  EXPECT_DOUBLE_EQ(one.rate_m_per_s, 1.0);
  EXPECT_FALSE(one.has_error());
  EXPECT_FALSE(estimator.ordinary_least_squares().has_error());  // 2 samples: no residual
  estimator.add(2.0, -2.0);
  estimator.add(3.0, -3.0);
  EXPECT_TRUE(estimator.batch_means().has_error());
  EXPECT_TRUE(estimator.ordinary_least_squares().has_error());
}

TEST(RemovalRate, RefusesBadInput) {
  EXPECT_THROW(RemovalRateEstimator(15), std::invalid_argument);
  EXPECT_THROW(RemovalRateEstimator(66), std::invalid_argument);
  EXPECT_THROW(RemovalRateEstimator(33), std::invalid_argument);
  EXPECT_NO_THROW(RemovalRateEstimator(16));
  RemovalRateEstimator estimator;
  estimator.add(1.0, 0.0);
  EXPECT_THROW(estimator.add(1.0, 0.0), std::invalid_argument);  // time must increase
  EXPECT_THROW(estimator.add(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(estimator.add(2.0, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(estimator.add(std::numeric_limits<double>::infinity(), 0.0),
               std::invalid_argument);
  EXPECT_EQ(estimator.samples(), 1);
}

TEST(RemovalRate, SmallerMaxBatchesKeepsAtLeastEight) {
  RemovalRateEstimator estimator(16);
  for (int i = 0; i < 100000; ++i) {
    estimator.add(i, -static_cast<double>(i));
    if (i >= 32) {
      ASSERT_GE(estimator.full_batches(), 8) << i;
    }
    ASSERT_LE(estimator.full_batches(), 16) << i;
  }
}

}  // namespace
}  // namespace kerf
