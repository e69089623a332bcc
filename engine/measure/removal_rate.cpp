#include "measure/removal_rate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "measure/student_t.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double relative(double se, double rate) {
  return rate == 0.0 ? std::numeric_limits<double>::infinity() : se / std::abs(rate);
}

}  // namespace

void LeastSquaresSums::merge(const LeastSquaresSums& other) {
  if (other.n == 0) return;
  if (n == 0) {
    *this = other;
    return;
  }
  const double na = static_cast<double>(n);
  const double nb = static_cast<double>(other.n);
  const double total = na + nb;
  // Differences of the means, through the origins: each term is small or exact.
  const double dt = (other.t0 - t0) + (other.mean_u - mean_u);
  const double dy = (other.y0 - y0) + (other.mean_v - mean_v);
  const double f = na * nb / total;
  stt += other.stt + dt * dt * f;
  sty += other.sty + dt * dy * f;
  syy += other.syy + dy * dy * f;
  mean_u += dt * (nb / total);
  mean_v += dy * (nb / total);
  n += other.n;
}

void BatchAccumulator::add(double t, double y) {
  if (n_ == 0) {
    t0_ = t;
    y0_ = y;
  }
  ++n_;
  const double u = t - t0_;
  const double v = y - y0_;
  su_.add(u);
  sv_.add(v);
  suu_.add(u * u);
  suv_.add(u * v);
  svv_.add(v * v);
}

LeastSquaresSums BatchAccumulator::sums() const {
  LeastSquaresSums s;
  s.n = n_;
  if (n_ == 0) return s;
  const double n = static_cast<double>(n_);
  const double su = su_.value();
  const double sv = sv_.value();
  s.t0 = t0_;
  s.y0 = y0_;
  s.mean_u = su / n;
  s.mean_v = sv / n;
  s.stt = std::max(0.0, suu_.value() - su * (su / n));
  s.sty = suv_.value() - su * (sv / n);
  s.syy = std::max(0.0, svv_.value() - sv * (sv / n));
  return s;
}

RemovalRateEstimator::RemovalRateEstimator(int max_batches) : max_batches_(max_batches) {
  if (max_batches < kMinMaxBatches || max_batches > kMaxMaxBatches || max_batches % 2 != 0) {
    throw std::invalid_argument("RemovalRateEstimator: max_batches = " +
                                std::to_string(max_batches) + " must be even and in [" +
                                std::to_string(kMinMaxBatches) + ", " +
                                std::to_string(kMaxMaxBatches) + "]");
  }
}

void RemovalRateEstimator::add(double t_s, double surface_y_m) {
  if (!std::isfinite(t_s) || !std::isfinite(surface_y_m)) {
    throw std::invalid_argument("RemovalRateEstimator::add: sample (t = " + format_number(t_s) +
                                " s, y = " + format_number(surface_y_m) + " m) is not finite");
  }
  if (samples_ > 0 && !(t_s > last_t_)) {
    throw std::invalid_argument("RemovalRateEstimator::add: t = " + format_number(t_s) +
                                " s is not after the previous sample's " + format_number(last_t_) +
                                " s");
  }
  last_t_ = t_s;
  ++samples_;
  current_.add(t_s, surface_y_m);
  if (current_.count() < capacity_) return;
  batches_[full_++] = current_.sums();
  current_ = {};
  if (full_ < max_batches_) return;
  // All full: merge neighbours pairwise, which keeps the batches contiguous and equal.
  for (int i = 0; i < full_ / 2; ++i) {
    LeastSquaresSums joined = batches_[2 * i];
    joined.merge(batches_[2 * i + 1]);
    batches_[i] = joined;
  }
  for (int i = full_ / 2; i < full_; ++i) batches_[i] = {};
  full_ /= 2;
  capacity_ *= 2;
}

std::string RemovalRateEstimator::state_defect() const {
  if (max_batches_ < kMinMaxBatches || max_batches_ > kMaxMaxBatches || max_batches_ % 2 != 0) {
    return "max_batches = " + std::to_string(max_batches_) + " is not even and in [" + std::to_string(kMinMaxBatches) +
           ", " + std::to_string(kMaxMaxBatches) + "]";
  }
  // add() merges as soon as every batch is full: fewer than max_batches are ever held.
  if (full_ < 0 || full_ >= max_batches_) {
    return "full_batches = " + std::to_string(full_) + " is out of range; allowed [0, " + std::to_string(max_batches_ - 1) + "]";
  }
  // The batch size starts at 2 and doubles; 2^52 samples a batch is beyond any run.
  constexpr std::int64_t kLargestBatch = std::int64_t{1} << 52;
  if (capacity_ < 2 || capacity_ > kLargestBatch || (capacity_ & (capacity_ - 1)) != 0) {
    return "batch_size = " + std::to_string(capacity_) + " is not a power of 2 in [2, 2^52]";
  }
  const std::int64_t partial = current_.count();
  if (partial < 0 || partial >= capacity_) {
    return "the partial batch's " + std::to_string(partial) + " samples are out of range; allowed [0, " +
           std::to_string(capacity_ - 1) + "]";
  }
  if (samples_ != full_ * capacity_ + partial) {
    return "samples = " + std::to_string(samples_) + " differs from the " + std::to_string(full_) + " full batches of " +
           std::to_string(capacity_) + " and the partial batch's " + std::to_string(partial);
  }
  return {};
}

RemovalRateEstimate RemovalRateEstimator::batch_means() const {
  RemovalRateEstimate e;
  const int k = full_;
  e.effective_batches = k;
  e.samples = static_cast<std::int64_t>(k) * capacity_;
  if (k == 0) {
    e.rate_m_per_s = kNaN;
  } else {
    double sum = 0.0;
    for (int j = 0; j < k; ++j) sum += -batches_[j].slope();
    e.rate_m_per_s = sum / k;
  }
  if (k < 2) {
    e.standard_error_m_per_s = e.half_width_95_m_per_s = e.relative_error = kNaN;
    return e;
  }
  double ss = 0.0;
  double lag1 = 0.0;
  double previous = 0.0;
  for (int j = 0; j < k; ++j) {
    const double d = -batches_[j].slope() - e.rate_m_per_s;
    ss += d * d;
    if (j > 0) lag1 += d * previous;
    previous = d;
  }
  e.standard_error_m_per_s = std::sqrt(ss / (k - 1) / k);
  e.half_width_95_m_per_s = student_t_975(k - 1) * e.standard_error_m_per_s;
  e.relative_error = relative(e.standard_error_m_per_s, e.rate_m_per_s);
  e.lag1_autocorrelation = (k >= 3 && ss > 0.0) ? lag1 / ss : 0.0;
  return e;
}

RemovalRateEstimate RemovalRateEstimator::ordinary_least_squares() const {
  LeastSquaresSums all;
  for (int j = 0; j < full_; ++j) all.merge(batches_[j]);
  all.merge(current_.sums());
  RemovalRateEstimate e;
  e.samples = all.n;
  e.rate_m_per_s = all.n >= 2 ? -all.slope() : kNaN;
  if (all.n < 3) {
    e.standard_error_m_per_s = e.half_width_95_m_per_s = e.relative_error = kNaN;
    return e;
  }
  // Residual sum of squares; rounding can make it a hair negative for an exact line.
  const double rss = std::max(0.0, all.syy - all.sty * all.sty / all.stt);
  const double s2 = rss / static_cast<double>(all.n - 2);
  e.standard_error_m_per_s = std::sqrt(s2 / all.stt);
  e.half_width_95_m_per_s = 1.959963984540054 * e.standard_error_m_per_s;
  e.relative_error = relative(e.standard_error_m_per_s, e.rate_m_per_s);
  return e;
}

}  // namespace kerf
