// The event-log removal rate (measure/event_log_rate.h): its sums on a hand-made log, and the
// coverage of its 95 % interval on compound Poisson processes of cascades, at a fixed time and
// at a sequential stop on a target error, as a run with run.target_rel_error makes one.
#include "measure/event_log_rate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "physics/fracture/fracture_module.h"

namespace kerf {
namespace {

RemovalEvent event(double t, int grain, double area) {
  RemovalEvent e;
  e.time = t;
  e.grain = grain;
  e.removed_area = area;
  return e;
}

TEST(EventLogRate, SumsByCascadeOnAHandMadeLog) {
  const std::vector<RemovalEvent> log = {
      event(0.5e-5, 1, 100.0),            // before the measurement: left out
      event(1.0e-5, 1, 1.0),              // grain 1's cascade: 1 + 2, the second 0.5 us later
      event(1.05e-5, 1, 2.0),
      event(1.07e-5, 2, 4.0),             // grain 2, meanwhile: a cascade of its own
      event(3.0e-5, 1, 1.0),              // grain 1 again, 19.5 us later: a new cascade
      event(2.0e-4, 3, 50.0)};            // after the end: left out
  const double window = 1e-3, from = 1e-5, to = 1e-4;
  const EventLogEstimate e = event_log_rate(log, from, to, window);
  EXPECT_EQ(e.events, 4);
  EXPECT_EQ(e.cascades, 3);
  EXPECT_DOUBLE_EQ(e.measured_time_s, 9e-5);
  EXPECT_DOUBLE_EQ(e.rate_m_per_s, 8.0 / (window * 9e-5));
  EXPECT_DOUBLE_EQ(e.standard_error_m_per_s, std::sqrt(9.0 + 16.0 + 1.0) / (window * 9e-5));
  EXPECT_DOUBLE_EQ(e.relative_error, std::sqrt(26.0) / 8.0);
  EXPECT_FALSE(e.has_error());  // 3 cascades: too few to give an error
  const EventLogEstimate none = event_log_rate({}, from, to, window);
  EXPECT_EQ(none.rate_m_per_s, 0.0);
  EXPECT_TRUE(std::isinf(none.relative_error));
}

TEST(EventLogRate, ATallyFedAsTheLogGrowsGivesTheSameBitsAsTheWholeLog) {
  std::vector<RemovalEvent> log;
  EventLogTally tally;
  for (int k = 0; k < 300; ++k) {
    log.push_back(event(1e-6 * (k / 3) + 1e-8 * (k % 3), k % 7, 1.0 + 0.01 * k));
    if (k % 11 == 0) tally.take_new(log, 2e-6);  // a run asks now and then, the log only grows
  }
  tally.take_new(log, 2e-6);
  const EventLogEstimate whole = event_log_rate(log, 2e-6, 1e-4, 1e-3);
  const EventLogEstimate grown = tally.estimate(2e-6, 1e-4, 1e-3);
  EXPECT_EQ(grown.events, whole.events);
  EXPECT_EQ(grown.cascades, whole.cascades);
  EXPECT_EQ(grown.rate_m_per_s, whole.rate_m_per_s);
  EXPECT_EQ(grown.standard_error_m_per_s, whole.standard_error_m_per_s);
  EXPECT_EQ(whole.events, 300 - 6);  // the first two microseconds' six events are before from_s
}

// Cascades arriving as a Poisson process at `rate_per_s`, each of a geometric number of
// events (mean 2.1, as at 20 m/s) 0.3 us apart on one of 40 grains, with lognormal areas.
struct CascadeProcess {
  double rate_per_s;
  double mean_cascade_area;  // of the process, for the truth
  std::vector<RemovalEvent> run(std::mt19937_64& rng, double duration_s) const {
    std::exponential_distribution<double> gap(rate_per_s);
    std::geometric_distribution<int> more(1.0 / 2.1);
    std::lognormal_distribution<double> area(0.0, 0.8);
    std::uniform_int_distribution<int> grain(0, 39);
    std::vector<RemovalEvent> log;
    for (double t = gap(rng); t < duration_s; t += gap(rng)) {
      const int g = grain(rng);
      const int n = 1 + more(rng);
      for (int k = 0; k < n; ++k) log.push_back(event(t + 0.3e-6 * k, g, area(rng)));
    }
    std::sort(log.begin(), log.end(), [](const RemovalEvent& a, const RemovalEvent& b) { return a.time < b.time; });
    return log;
  }
};

constexpr double kWindow = 500e-6;

CascadeProcess reference_like() {
  // 150 cascades a millisecond; E[area] of lognormal(0, 0.8) = exp(0.32); 2.1 events a cascade.
  return CascadeProcess{1.5e5, 2.1 * std::exp(0.32)};
}

TEST(EventLogRate, TheIntervalCoversTheTrueRateAsOftenAsItClaims) {
  const CascadeProcess process = reference_like();
  const double truth = process.rate_per_s * process.mean_cascade_area / kWindow;
  std::mt19937_64 rng(20261222);
  const int replicas = 4000;
  int covered = 0;
  for (int r = 0; r < replicas; ++r) {
    const double duration = 1e-3;
    const std::vector<RemovalEvent> log = process.run(rng, duration);
    const EventLogEstimate e = event_log_rate(log, 0.0, duration, kWindow);
    ASSERT_TRUE(e.has_error());
    covered += std::abs(e.rate_m_per_s - truth) <= 1.96 * e.standard_error_m_per_s;
  }
  const double coverage = static_cast<double>(covered) / replicas;
  std::printf("coverage at a fixed time: %.4f of %d\n", coverage, replicas);
  // 4000 replicas: the binomial sd of a true 95 % is 0.0034.
  EXPECT_GT(coverage, 0.93) << coverage;
  EXPECT_LT(coverage, 0.97) << coverage;
}

TEST(EventLogRate, AStopOnATargetErrorStillCoversAtLeast93Percent) {
  // A run with run.target_rel_error looks at the estimate as it goes and stops at the first
  // look that meets the target: the interval it stops with is read at a favourable moment.
  const CascadeProcess process = reference_like();
  const double truth = process.rate_per_s * process.mean_cascade_area / kWindow;
  std::mt19937_64 rng(7);
  const int replicas = 2000;
  const double target = 0.1, look_every = 5e-5, longest = 5e-3;  // it stops near 1.3 ms
  int covered = 0, stopped = 0;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<RemovalEvent> log = process.run(rng, longest);
    for (double t = look_every; t <= longest; t += look_every) {
      const EventLogEstimate e = event_log_rate(log, 0.0, t, kWindow);
      if (!e.has_error() || e.relative_error > target) continue;
      ++stopped;
      covered += std::abs(e.rate_m_per_s - truth) <= 1.96 * e.standard_error_m_per_s;
      break;
    }
  }
  EXPECT_EQ(stopped, replicas);
  const double coverage = static_cast<double>(covered) / stopped;
  std::printf("coverage at a sequential stop: %.4f of %d\n", coverage, stopped);
  EXPECT_GT(coverage, 0.93) << coverage;
}

}  // namespace
}  // namespace kerf
