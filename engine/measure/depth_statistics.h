// Running statistics of the median crack depth hc_m of removal events (docs/model.md section 4:
// the subsurface damage, reported but not removed), in bounded memory.
//
// Exact: count, mean, sample standard deviation (Welford's recurrence), min and max.
// Approximate: quantiles (p50, p90), from a fixed histogram with equal bins on a log scale,
// by default 100 bins per decade over [1 nm, 1 mm] (602 counters with the under- and
// overflow bins, ~5 KB, whatever the number of events). quantile(q) finds the bin holding the
// ceil(q n)-th smallest depth, x_(ceil(q n)) (the inverse of the empirical CDF), and
// interpolates geometrically within it, the bin's ends narrowed to [min, max]; so the result
// and x_(ceil(q n)) share a bin and differ by less than the bin ratio: relative error below
// quantile_resolution() = 10^(1 / bins_per_decade) - 1 (2.3 % by default). Depths outside
// the range fall in the under- or overflow bin, whose ends are min and lo (hi and max): the
// quantile is then only bounded by those.
// For the defaults, F_crit = 0.03 N gives hc_m = 2.8 um; a force of 1 N, 29 um.
#pragma once

#include <cstdint>
#include <vector>

namespace kerf {

struct DepthHistogramRange {
  double lo_m = 1e-9;
  double hi_m = 1e-3;
  int bins_per_decade = 100;
};

// Throws std::invalid_argument unless 0 < lo < hi (finite), 1 <= bins_per_decade <= 10000 and
// the histogram has at most 10^6 bins.
void validate_depth_histogram_range(const DepthHistogramRange& range);

class DepthStatistics {
 public:
  explicit DepthStatistics(const DepthHistogramRange& range = {});

  // One event's depth, m. Throws std::invalid_argument for a depth that is not finite and
  // positive.
  void add(double depth_m);
  // The statistics of both sets, as if every depth had been added here (the histogram
  // exactly; mean and variance up to rounding, by Chan's formula). Throws
  // std::invalid_argument if the ranges differ.
  void merge(const DepthStatistics& other);

  std::int64_t count() const { return n_; }
  // 0 for no depths (mean, min, max) or fewer than two (standard deviation).
  double mean() const { return mean_; }
  double standard_deviation() const;  // sample (n - 1) standard deviation
  double min() const { return n_ > 0 ? min_ : 0.0; }
  double max() const { return n_ > 0 ? max_ : 0.0; }
  // q in [0, 1]: q = 0 gives min, q = 1 max. NaN for no depths. Throws
  // std::invalid_argument for q outside [0, 1].
  double quantile(double q) const;
  double p50() const { return quantile(0.5); }
  double p90() const { return quantile(0.9); }
  double quantile_resolution() const;

  const DepthHistogramRange& range() const { return range_; }
  // Counts: [0] below lo, [1..bins] the log bins, [bins + 1] at or above hi.
  const std::vector<std::int64_t>& histogram() const { return counts_; }

 private:
  int bin_of(double depth) const;
  double lower_edge(int bin) const;  // of a regular bin 1..bins (bins + 1: hi)

  DepthHistogramRange range_;
  int bins_ = 0;
  std::vector<std::int64_t> counts_;
  std::int64_t n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace kerf
