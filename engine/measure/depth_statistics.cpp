#include "measure/depth_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {
namespace {

constexpr int kMaxBins = 1000000;

// The number of log bins: the decades times bins_per_decade, rounded up to a whole bin (the
// top edge is then at or just above hi).
int bin_count(const DepthHistogramRange& r) {
  return static_cast<int>(std::ceil(std::log10(r.hi_m / r.lo_m) * r.bins_per_decade - 1e-9));
}

}  // namespace

void validate_depth_histogram_range(const DepthHistogramRange& r) {
  if (!std::isfinite(r.lo_m) || !std::isfinite(r.hi_m) || !(r.lo_m > 0.0) || !(r.hi_m > r.lo_m)) {
    throw std::invalid_argument("depth histogram range [" + format_number(r.lo_m) + ", " +
                                format_number(r.hi_m) +
                                "] m must be finite with 0 < lo < hi");
  }
  if (r.bins_per_decade < 1 || r.bins_per_decade > 10000) {
    throw std::invalid_argument("depth histogram bins_per_decade = " +
                                std::to_string(r.bins_per_decade) + " must be in [1, 10000]");
  }
  if (std::log10(r.hi_m / r.lo_m) * r.bins_per_decade > kMaxBins) {
    throw std::invalid_argument("depth histogram: more than " + std::to_string(kMaxBins) +
                                " bins");
  }
}

DepthStatistics::DepthStatistics(const DepthHistogramRange& range) : range_(range) {
  validate_depth_histogram_range(range_);
  bins_ = std::max(1, bin_count(range_));
  counts_.assign(static_cast<size_t>(bins_) + 2, 0);
}

double DepthStatistics::lower_edge(int bin) const {
  return range_.lo_m * std::pow(10.0, static_cast<double>(bin - 1) / range_.bins_per_decade);
}

int DepthStatistics::bin_of(double depth) const {
  if (depth < range_.lo_m) return 0;
  const double u = std::log10(depth / range_.lo_m) * range_.bins_per_decade;
  int bin = static_cast<int>(std::clamp<double>(std::floor(u), 0.0, bins_)) + 1;
  // log10 can round across an edge: settle the bin against the edges quantile() uses.
  if (bin > 1 && depth < lower_edge(bin)) --bin;
  if (bin <= bins_ && depth >= lower_edge(bin + 1)) ++bin;
  return bin;
}

void DepthStatistics::add(double depth_m) {
  if (!std::isfinite(depth_m) || !(depth_m > 0.0)) {
    throw std::invalid_argument("crack depth = " + format_number(depth_m) +
                                " m must be finite and positive");
  }
  ++counts_[static_cast<size_t>(bin_of(depth_m))];
  if (n_ == 0) {
    min_ = max_ = depth_m;
  } else {
    min_ = std::min(min_, depth_m);
    max_ = std::max(max_, depth_m);
  }
  ++n_;
  const double d = depth_m - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (depth_m - mean_);
}

void DepthStatistics::merge(const DepthStatistics& other) {
  if (other.range_.lo_m != range_.lo_m || other.range_.hi_m != range_.hi_m ||
      other.range_.bins_per_decade != range_.bins_per_decade) {
    throw std::invalid_argument("DepthStatistics::merge: the histogram ranges differ");
  }
  if (other.n_ == 0) return;
  if (n_ == 0) {
    *this = other;
    return;
  }
  for (size_t b = 0; b < counts_.size(); ++b) counts_[b] += other.counts_[b];
  const double na = static_cast<double>(n_);
  const double nb = static_cast<double>(other.n_);
  const double total = na + nb;
  const double d = other.mean_ - mean_;
  m2_ += other.m2_ + d * d * (na * nb / total);
  mean_ += d * (nb / total);
  n_ += other.n_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

double DepthStatistics::standard_deviation() const {
  if (n_ < 2) return 0.0;
  return std::sqrt(std::max(0.0, m2_) / static_cast<double>(n_ - 1));
}

double DepthStatistics::quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("depth quantile q = " + format_number(q) +
                                " must be in [0, 1]");
  }
  if (n_ == 0) return std::numeric_limits<double>::quiet_NaN();
  if (q == 0.0) return min_;
  if (q == 1.0) return max_;
  const double rank = q * static_cast<double>(n_);
  std::int64_t below = 0;
  for (int b = 0; b <= bins_ + 1; ++b) {
    const std::int64_t c = counts_[static_cast<size_t>(b)];
    if (c == 0) continue;
    if (static_cast<double>(below + c) >= rank) {
      const double f = (rank - static_cast<double>(below)) / static_cast<double>(c);
      const double lower = std::max(min_, b == 0 ? min_ : lower_edge(b));
      const double upper = std::min(max_, b == bins_ + 1 ? max_ : lower_edge(b + 1));
      const double value = lower * std::pow(upper / lower, f);
      return std::clamp(value, lower, upper);
    }
    below += c;
  }
  return max_;  // not reached: the counts sum to n
}

double DepthStatistics::quantile_resolution() const {
  return std::pow(10.0, 1.0 / range_.bins_per_decade) - 1.0;
}

}  // namespace kerf
