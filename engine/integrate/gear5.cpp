#include "integrate/gear5.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {

namespace {

// Gear's corrector coefficients for six values, forces that depend on velocities (gear5.h).
constexpr double kC0 = 3.0 / 16.0;
constexpr double kC1 = 251.0 / 360.0;
constexpr double kC3 = 11.0 / 18.0;
constexpr double kC4 = 1.0 / 6.0;
constexpr double kC5 = 1.0 / 60.0;

// Saved state: header, the dt the r_k are scaled with, the last error estimate (so that a
// resumed run reports the same), then r2..r5.
constexpr size_t kScalars = 3;
constexpr size_t kDerivativeArrays = 4;

// The two loops over all degrees of freedom. __restrict: q, v and a do not overlap each other
// (checked once per call) nor the integrator's own arrays; it lets the compiler vectorise
// without run-time alias checks over seven streams.
void predict_step(size_t n, double dt, double* __restrict q, double* __restrict v,
                  double* __restrict r2, double* __restrict r3, double* __restrict r4,
                  const double* __restrict r5) {
  const double inv_dt = 1.0 / dt;
  for (size_t i = 0; i < n; ++i) {
    const double d2 = r2[i], d3 = r3[i], d4 = r4[i], d5 = r5[i];
    // The increment is formed before it meets q, smallest terms first: q (positions of 1e-4 m)
    // moves by far less than itself per step. A degree of freedom with r2..r5 = 0 (a = 0)
    // moves by exactly dt v.
    q[i] += dt * v[i] + (((d5 + d4) + d3) + d2);
    v[i] += (((5.0 * d5 + 4.0 * d4) + 3.0 * d3) + 2.0 * d2) * inv_dt;
    r2[i] = ((10.0 * d5 + 6.0 * d4) + 3.0 * d3) + d2;
    r3[i] = (10.0 * d5 + 4.0 * d4) + d3;
    r4[i] = 5.0 * d5 + d4;  // r5 is its own prediction
  }
}

// Returns max |delta|. The max reduction keeps this loop scalar: GCC vectorises a max of
// doubles only under -ffinite-math-only, which kerf does not use.
double correct_step(size_t n, double dt, const double* __restrict a, double* __restrict q,
                    double* __restrict v, double* __restrict r2, double* __restrict r3,
                    double* __restrict r4, double* __restrict r5) {
  const double h2 = 0.5 * dt * dt;
  const double c1_over_dt = kC1 / dt;
  double max_abs_delta = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double r2_corrected = h2 * a[i];
    const double delta = r2_corrected - r2[i];
    q[i] += kC0 * delta;
    v[i] += c1_over_dt * delta;
    r2[i] = r2_corrected;  // c2 = 1: r2 becomes dt^2/2 a_new, without the rounding of a sum
    r3[i] += kC3 * delta;
    r4[i] += kC4 * delta;
    r5[i] += kC5 * delta;
    max_abs_delta = std::max(max_abs_delta, std::abs(delta));
  }
  return max_abs_delta;
}

}  // namespace

Gear5Integrator::Gear5Integrator(size_t dofs)
    : dofs_(dofs),
      sequence_(integrator_name(IntegratorKind::kGear5), dofs),
      r2_(dofs, 0.0),
      r3_(dofs, 0.0),
      r4_(dofs, 0.0),
      r5_(dofs, 0.0) {
  ranges_.push_back({0, dofs});
}

void Gear5Integrator::prime(std::span<const double> q, std::span<const double> v,
                            std::span<const double> a) {
  sequence_.check_state_sizes("prime", q.size(), v.size(), a.size());
  std::copy(a.begin(), a.end(), r2_.begin());
  std::fill(r3_.begin(), r3_.end(), 0.0);
  std::fill(r4_.begin(), r4_.end(), 0.0);
  std::fill(r5_.begin(), r5_.end(), 0.0);
  scaled_dt_ = 0.0;
  last_error_ = {};
  sequence_.on_prime();
}

void Gear5Integrator::prime_with_higher_derivatives(std::span<const double> a,
                                                    std::span<const double> d3,
                                                    std::span<const double> d4,
                                                    std::span<const double> d5) {
  sequence_.check_size("prime_with_higher_derivatives", "a", a.size());
  sequence_.check_size("prime_with_higher_derivatives", "d3", d3.size());
  sequence_.check_size("prime_with_higher_derivatives", "d4", d4.size());
  sequence_.check_size("prime_with_higher_derivatives", "d5", d5.size());
  std::copy(a.begin(), a.end(), r2_.begin());
  std::copy(d3.begin(), d3.end(), r3_.begin());
  std::copy(d4.begin(), d4.end(), r4_.begin());
  std::copy(d5.begin(), d5.end(), r5_.begin());
  scaled_dt_ = 0.0;
  last_error_ = {};
  sequence_.on_prime();
}

void Gear5Integrator::rescale_to(double dt) {
  if (dt == scaled_dt_) return;
  double f2, f3, f4, f5;
  if (scaled_dt_ == 0.0) {
    // Plain derivatives from prime(): scale by dt^k/k!. f2 * a is the same product h2 * a as
    // correct() computes, so a constant acceleration gives delta = 0 exactly.
    f2 = 0.5 * dt * dt;
    f3 = f2 * dt / 3.0;
    f4 = f3 * dt / 4.0;
    f5 = f4 * dt / 5.0;
  } else {
    const double ratio = dt / scaled_dt_;
    f2 = ratio * ratio;
    f3 = f2 * ratio;
    f4 = f3 * ratio;
    f5 = f4 * ratio;
  }
  for (const DofRange& r : ranges_) {
    for (size_t i = r.begin; i < r.end; ++i) {
      r2_[i] *= f2;
      r3_[i] *= f3;
      r4_[i] *= f4;
      r5_[i] *= f5;
    }
  }
  scaled_dt_ = dt;
}

void Gear5Integrator::predict(double dt, std::span<double> q, std::span<double> v) {
  sequence_.check_size("predict", "q", q.size());
  sequence_.check_size("predict", "v", v.size());
  sequence_.check_distinct("predict", q, v);
  sequence_.on_predict(dt);
  rescale_to(dt);
  over_parts(ranges_, [&](size_t b, size_t end) {
    predict_step(end - b, dt, q.data() + b, v.data() + b, r2_.data() + b, r3_.data() + b, r4_.data() + b,
                 r5_.data() + b);
    return 0.0;
  });
}

void Gear5Integrator::correct(double dt, std::span<const double> a, std::span<double> q,
                              std::span<double> v) {
  sequence_.check_state_sizes("correct", q.size(), v.size(), a.size());
  sequence_.check_distinct("correct", q, v);
  sequence_.check_distinct("correct", q, a);
  sequence_.check_distinct("correct", v, a);
  sequence_.on_correct(dt);
  const double max_abs_delta = over_parts(ranges_, [&](size_t b, size_t end) {
    return correct_step(end - b, dt, a.data() + b, q.data() + b, v.data() + b, r2_.data() + b, r3_.data() + b,
                        r4_.data() + b, r5_.data() + b);
  });
  // Rounding is monotonic, so these equal the largest |c0 delta| and |c1 delta / dt| exactly.
  last_error_ = {kC0 * max_abs_delta, kC1 / dt * max_abs_delta};
}

std::vector<double> Gear5Integrator::internal_state() const {
  sequence_.on_save();
  std::vector<double> state(StepSequence::kHeaderSize + kScalars + kDerivativeArrays * dofs_);
  sequence_.write_header(kind(), state.data());
  auto out = state.begin() + StepSequence::kHeaderSize;
  *out++ = scaled_dt_;
  *out++ = last_error_.max_position_correction;
  *out++ = last_error_.max_velocity_correction;
  for (const auto* r : {&r2_, &r3_, &r4_, &r5_}) out = std::copy(r->begin(), r->end(), out);
  return state;
}

void Gear5Integrator::check_internal_state(std::span<const double> state) const {
  sequence_.check_restore(kind(), state, StepSequence::kHeaderSize + kScalars + kDerivativeArrays * dofs_);
  const double scaled_dt = state[StepSequence::kHeaderSize];
  if (!(scaled_dt >= 0.0)) {
    throw std::invalid_argument("checkpoint: integrator_state[" + std::to_string(StepSequence::kHeaderSize) +
                                "] (gear5's saved dt) = " + format_number(scaled_dt) +
                                " s is out of range; allowed [0, inf) (0: not yet scaled)");
  }
}

void Gear5Integrator::restore_internal_state(std::span<const double> state) {
  check_internal_state(state);
  sequence_.on_restore(kind(), state,
                       StepSequence::kHeaderSize + kScalars + kDerivativeArrays * dofs_);
  auto in = state.begin() + StepSequence::kHeaderSize;
  scaled_dt_ = *in++;
  last_error_.max_position_correction = *in++;
  last_error_.max_velocity_correction = *in++;
  for (auto* r : {&r2_, &r3_, &r4_, &r5_}) {
    std::copy(in, in + static_cast<std::ptrdiff_t>(dofs_), r->begin());
    in += static_cast<std::ptrdiff_t>(dofs_);
  }
}

}  // namespace kerf
