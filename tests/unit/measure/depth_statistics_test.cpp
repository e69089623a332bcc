// Running statistics of median crack depths against exact values for known samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "measure/depth_statistics.h"
#include "scene/standard_normal.h"
#include "scene/unit_uniform.h"

namespace kerf {
namespace {

constexpr double kUm = 1e-6;

// The inverse empirical CDF, x_(ceil(q n)) (1-based), which quantile() approximates.
double order_statistic(std::vector<double> sorted, double q) {
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::ceil(q * static_cast<double>(sorted.size()));
  return sorted[static_cast<size_t>(std::max(1.0, rank)) - 1];
}

TEST(DepthStatistics, OneToOneHundredMicrometres) {
  // 1, 2, ..., 100 um: mean 50.5 um, sample sd sqrt(n (n + 1) / 12) = sqrt(841.666...) um
  // = 29.0115 um, max 100 um; x_(50) = 50 um, x_(90) = 90 um.
  DepthStatistics s;
  for (int i = 1; i <= 100; ++i) s.add(i * kUm);
  EXPECT_EQ(s.count(), 100);
  EXPECT_NEAR(s.mean(), 50.5 * kUm, 1e-12 * kUm);
  EXPECT_NEAR(s.standard_deviation(), std::sqrt(100.0 * 101.0 / 12.0) * kUm, 1e-12 * kUm);
  EXPECT_EQ(s.max(), 100 * kUm);
  EXPECT_EQ(s.min(), 1 * kUm);
  const double tol = s.quantile_resolution();
  EXPECT_NEAR(tol, std::pow(10.0, 0.01) - 1.0, 1e-15);  // 2.33 % at 100 bins per decade
  EXPECT_NEAR(s.p50() / (50 * kUm), 1.0, tol);
  EXPECT_NEAR(s.p90() / (90 * kUm), 1.0, tol);
  EXPECT_EQ(s.quantile(0.0), 1 * kUm);
  EXPECT_EQ(s.quantile(1.0), 100 * kUm);
}

TEST(DepthStatistics, QuantilesOfALognormalSampleWithinOneBin) {
  // Depths around 4 um (the median crack at 0.05 N), lognormal with sigma = 0.6.
  std::mt19937_64 rng(4);
  std::vector<double> depths;
  DepthStatistics s;
  for (int i = 0; i < 100000; ++i) {
    const double d = 4 * kUm * std::exp(0.6 * standard_normal_quantile(uniform_open01(rng)));
    depths.push_back(d);
    s.add(d);
  }
  double sum = 0.0;
  for (double d : depths) sum += d;
  const double mean = sum / depths.size();
  double ss = 0.0;
  for (double d : depths) ss += (d - mean) * (d - mean);
  EXPECT_NEAR(s.mean(), mean, 1e-12 * mean);
  EXPECT_NEAR(s.standard_deviation(), std::sqrt(ss / (depths.size() - 1)), 1e-10 * mean);
  EXPECT_EQ(s.max(), *std::max_element(depths.begin(), depths.end()));
  for (double q : {0.01, 0.1, 0.5, 0.9, 0.99}) {
    EXPECT_NEAR(s.quantile(q) / order_statistic(depths, q), 1.0, s.quantile_resolution()) << q;
  }
  // The geometric interpolation inside a bin does better than the bound on a smooth sample.
  EXPECT_NEAR(s.p50() / order_statistic(depths, 0.5), 1.0, 0.002);
}

TEST(DepthStatistics, MergeEqualsAddingEverything) {
  DepthStatistics all, a, b;
  for (int i = 1; i <= 300; ++i) {
    const double d = (0.5 + 0.37 * i) * kUm;
    all.add(d);
    (i % 3 == 0 ? a : b).add(d);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_NEAR(a.mean(), all.mean(), 1e-12 * all.mean());
  EXPECT_NEAR(a.standard_deviation(), all.standard_deviation(), 1e-12 * all.mean());
  EXPECT_EQ(a.max(), all.max());
  EXPECT_EQ(a.min(), all.min());
  EXPECT_EQ(a.histogram(), all.histogram());
  EXPECT_EQ(a.p50(), all.p50());
  EXPECT_EQ(a.p90(), all.p90());
  DepthStatistics empty;
  empty.merge(all);
  EXPECT_EQ(empty.p90(), all.p90());
  EXPECT_THROW(a.merge(DepthStatistics({1e-9, 1e-3, 50})), std::invalid_argument);
}

TEST(DepthStatistics, SmallAndEdgeCases) {
  DepthStatistics s;
  EXPECT_EQ(s.count(), 0);
  EXPECT_TRUE(std::isnan(s.p50()));
  EXPECT_EQ(s.standard_deviation(), 0.0);
  s.add(3 * kUm);
  // One depth: every quantile is that depth (the bin narrowed to [min, max]).
  EXPECT_EQ(s.p50(), 3 * kUm);
  EXPECT_EQ(s.p90(), 3 * kUm);
  EXPECT_EQ(s.standard_deviation(), 0.0);
  // Out of range: a depth below lo and one above hi land in the end bins, and the quantiles
  // stay within [min, max].
  DepthStatistics narrow({1 * kUm, 10 * kUm, 10});
  for (double d : {0.2 * kUm, 5 * kUm, 50 * kUm}) narrow.add(d);
  EXPECT_EQ(narrow.histogram().front(), 1);
  EXPECT_EQ(narrow.histogram().back(), 1);
  EXPECT_GE(narrow.quantile(0.1), 0.2 * kUm);
  EXPECT_LE(narrow.quantile(0.1), 1 * kUm);
  EXPECT_GE(narrow.quantile(0.99), 10 * kUm);
  EXPECT_LE(narrow.quantile(0.99), 50 * kUm);
  EXPECT_EQ(narrow.max(), 50 * kUm);
  // A depth exactly on a bin edge goes into the bin it starts.
  DepthStatistics edges({1 * kUm, 100 * kUm, 1});
  edges.add(10 * kUm);
  EXPECT_EQ(edges.histogram()[2], 1);
}

TEST(DepthStatistics, RefusesBadInput) {
  DepthStatistics s;
  EXPECT_THROW(s.add(0.0), std::invalid_argument);
  EXPECT_THROW(s.add(-1e-6), std::invalid_argument);
  EXPECT_THROW(s.add(NAN), std::invalid_argument);
  EXPECT_THROW(s.add(INFINITY), std::invalid_argument);
  EXPECT_THROW(s.quantile(1.5), std::invalid_argument);
  EXPECT_THROW(s.quantile(-0.1), std::invalid_argument);
  EXPECT_THROW(DepthStatistics({0.0, 1e-3, 100}), std::invalid_argument);
  EXPECT_THROW(DepthStatistics({1e-3, 1e-3, 100}), std::invalid_argument);
  EXPECT_THROW(DepthStatistics({1e-9, 1e-3, 0}), std::invalid_argument);
  EXPECT_EQ(s.count(), 0);
}

}  // namespace
}  // namespace kerf
