// The removal rate (docs/model.md section 7): the slope of the mean surface position y_s(t)
// against time, with a statistical uncertainty that is honest for a staircase curve.
//
// Sign and unit: y points up (from the surface towards the wire), so removal lowers y_s. The
// rate reported is rr = -dy_s/dt in m/s: positive when material is removed.
//
// Why not the ordinary least-squares error: y_s(t) is a staircase. It moves only at removal
// events, which are rare and discrete, and a removed fragment never comes back, so
// y_s(t) - y_s(0) + rr t is a sum of independent increments (a random walk, not white noise
// about a line). Its residuals about the fitted line are correlated over the whole run, and
// the textbook OLS standard error, which assumes independent residuals, is far too small (the
// coverage test measures it: on curves of ~2000 events sampled 16000 times, its nominal 95 %
// interval covers the truth in 1 % of curves, the batch-means one in 95 %).
//
// The estimator: batch means on the slope. The run is cut into k contiguous batches of equal
// sample count; b_j is the least-squares slope within batch j, and
//     rr = -mean_j(b_j),    standard error = sd_j(b_j) / sqrt(k)    (sd with k - 1).
// Assumptions:
//   - the process is stationary in its increments (a constant mean rate over the run: start
//     feeding samples after any running-in transient);
//   - batch slopes are independent: exact for independent increments (a slope fitted within a
//     batch depends only on the increments inside it) and approximately true for stationary
//     noise whose correlation time is short against a batch;
//   - batch slopes are close enough to normal that mean +- 1.96 se (or, better, the Student t
//     half-width below, with k - 1 degrees of freedom) is a 95 % interval: this needs several
//     removal events per batch. Measured on Poisson staircases with 62 batches (2000 curves
//     each): the t interval covers 95 % at 10-300 events per batch, 93 % at 1 per batch, 89 %
//     at 0.3 per batch (20 events in the run). relative_error and the event count tell you.
//   - a fixed sampling cadence, so that batches of equal count are of equal duration and the
//     plain mean of their slopes is the efficient combination. Times must increase strictly.
// For a random walk about the line, the mean of k batch slopes has the same variance as the
// slope fitted to the whole run (6 sigma^2 / (5 T) for either), so nothing is lost; for white
// noise about the line it is noisier than the global fit, which is the price of robustness.
//
// Bounded memory: at most max_batches (16..64, even; default 64) batches of accumulated
// co-moments are kept. Batches start at 2 samples; when all max_batches are full, neighbours
// merge pairwise (max_batches / 2 batches of twice the size) and filling continues. So after
// the first 2 * max_batches samples there are always between max_batches / 2 and max_batches
// full batches (32-64 by default), plus one partial batch being filled, whatever the number of
// samples (10^7 samples occupy the same 4 KB as 10^3). The partial batch (less than 2 / max_batches
// of the run) is left out of the batch-means estimate, so that all its batches are equal; the
// plain least-squares fit below uses every sample.
//
// Precision: the batch being filled keeps compensated sums of (t - t0, y - y0) about its first
// sample; a full batch keeps (n, origin, means, and the co-moments Stt, Sty, Syy about the
// means) and is merged by Chan's formula; never raw sums of absolute t^2. A straight line of
// 10^7 samples comes back to ~1e-15 relative; positions of ~1e-4 m that move by ~1e-9 m per
// event keep their precision.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace kerf {

// Least-squares sums of a set of (t, y) samples: the co-moments about the means, with the
// means kept relative to an origin (t0, y0), the set's first sample, so that a set far from
// t = 0 or y = 0 keeps the precision of its own spread.
struct LeastSquaresSums {
  std::int64_t n = 0;
  double t0 = 0.0;      // origin, s
  double y0 = 0.0;      // origin, m
  double mean_u = 0.0;  // mean of t - t0
  double mean_v = 0.0;  // mean of y - y0
  double stt = 0.0;     // sum (t - mean t)^2
  double sty = 0.0;     // sum (t - mean t)(y - mean y)
  double syy = 0.0;     // sum (y - mean y)^2

  // This set joined by `other` (Chan, Golub & LeVeque), keeping this set's origin.
  void merge(const LeastSquaresSums& other);
  // dy/dt; needs n >= 2.
  double slope() const { return sty / stt; }
};

// A Neumaier-compensated sum: the rounding error of each addition is carried along, so the
// result is within a few ulp of the exact sum whatever the number of terms.
struct CompensatedSum {
  double sum = 0.0;
  double compensation = 0.0;

  void add(double x) {
    const double t = sum + x;
    compensation += (std::abs(sum) >= std::abs(x)) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + compensation; }
};

// The batch being filled: compensated raw sums of u = t - t0 and v = y - y0 about its first
// sample (raw sums about a sample of the batch are well conditioned: for evenly spaced t,
// Suu - Su^2 / n loses only a factor 4). Welford's recurrence about t = 0 was tried first: its
// running mean drifts by up to n ulp of |t|, a slope error of 1e-9 on batches of 2^18 samples
// at t ~ 1 ms.
class BatchAccumulator {
 public:
  void add(double t, double y);
  std::int64_t count() const { return n_; }
  LeastSquaresSums sums() const;

 private:
  std::int64_t n_ = 0;
  double t0_ = 0.0;
  double y0_ = 0.0;
  CompensatedSum su_, sv_, suu_, suv_, svv_;
};

struct RemovalRateEstimate {
  double rate_m_per_s = 0.0;            // rr = -dy_s/dt, > 0 when material is removed
  double standard_error_m_per_s = 0.0;  // of rate_m_per_s
  double half_width_95_m_per_s = 0.0;   // Student t (batch means) or normal (OLS) 95 % half-width
  double relative_error = 0.0;          // standard_error / |rate| (infinite for a zero rate)
  // Batch means: the number of full, equal batches in the estimate (degrees of freedom + 1).
  // OLS: 0 (not a batch estimate).
  int effective_batches = 0;
  std::int64_t samples = 0;             // samples that entered this estimate
  // Batch means only: lag-1 autocorrelation of the batch slopes, a check of their
  // independence. |r1| well above 2 / sqrt(k) says batches are shorter than the correlation
  // time (not expected for a staircase); 0 for OLS or fewer than 3 batches.
  double lag1_autocorrelation = 0.0;

  // Whether the error is defined (batch means: at least 2 batches; OLS: at least 3 samples).
  // When false, standard_error, half_width and relative_error are NaN.
  bool has_error() const { return !std::isnan(standard_error_m_per_s); }
};

class RemovalRateEstimator {
 public:
  static constexpr int kDefaultMaxBatches = 64;
  static constexpr int kMinMaxBatches = 16;  // so that at least 8 batches remain after a merge
  static constexpr int kMaxMaxBatches = 64;  // the fixed storage

  // Throws std::invalid_argument unless max_batches is even and in [16, 64].
  explicit RemovalRateEstimator(int max_batches = kDefaultMaxBatches);

  // One sample: time (s) and mean surface position y_s (m). Throws std::invalid_argument for a
  // value that is not finite or a time not after the previous one.
  void add(double t_s, double surface_y_m);

  std::int64_t samples() const { return samples_; }
  int max_batches() const { return max_batches_; }
  // The full batches now held (all of batch_size() samples), and the partial one's count.
  int full_batches() const { return full_; }
  std::int64_t batch_size() const { return capacity_; }
  std::int64_t partial_batch_samples() const { return current_.count(); }

  // Batch means on the slope, over the full batches (header comment). Rate NaN for no full
  // batch; standard error NaN for fewer than 2.
  RemovalRateEstimate batch_means() const;
  // Ordinary least squares over every sample, with its naive standard error
  // sqrt(s^2 / Stt), s^2 = residual sum of squares / (n - 2): valid only for independent
  // residuals, which a staircase does not have. For comparison; do not report it as the error.
  RemovalRateEstimate ordinary_least_squares() const;

  // Why this state could not have come from the constructor and add() (a count out of its
  // range, batches that do not add up to the samples), or an empty string: for one read back
  // from a checkpoint's bytes, before it is used to index its batches.
  std::string state_defect() const;

 private:
  std::array<LeastSquaresSums, kMaxMaxBatches> batches_{};
  BatchAccumulator current_;
  int max_batches_ = kDefaultMaxBatches;
  int full_ = 0;
  std::int64_t capacity_ = 2;
  std::int64_t samples_ = 0;
  double last_t_ = 0.0;
};

}  // namespace kerf
