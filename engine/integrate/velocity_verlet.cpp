#include "integrate/velocity_verlet.h"

#include <algorithm>
#include <cmath>

namespace kerf {

namespace {

// Saved state: header, the last error estimate (so that a resumed run reports the same),
// then the last accelerations.
constexpr size_t kScalars = 2;

// The two loops over a run of degrees of freedom [0, n). Plain functions with __restrict
// pointers and values, not lambdas over captured references: a double captured by reference
// may alias every store to a double, and the loop then reloads it at each element.
void predict_run(size_t n, double dt, double* __restrict q, double* __restrict v, double* __restrict v_half,
                 const double* __restrict a_old) {
  const double half_dt = 0.5 * dt;
  for (size_t i = 0; i < n; ++i) {
    const double kick = half_dt * a_old[i];
    const double vh = v[i] + kick;
    v_half[i] = vh;
    q[i] += dt * vh;
    v[i] = vh + kick;  // the explicit estimate of v(t + dt), see velocity_verlet.h
  }
}

// Returns max |corrected - predicted| velocity.
double correct_run(size_t n, double dt, const double* __restrict a, double* __restrict v,
                   const double* __restrict v_half, double* __restrict a_old) {
  const double half_dt = 0.5 * dt;
  double largest = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double corrected = v_half[i] + half_dt * a[i];
    largest = std::max(largest, std::abs(corrected - v[i]));
    v[i] = corrected;
    a_old[i] = a[i];
  }
  return largest;
}

}  // namespace

VelocityVerletIntegrator::VelocityVerletIntegrator(size_t dofs)
    : dofs_(dofs),
      sequence_(integrator_name(IntegratorKind::kVelocityVerlet), dofs),
      last_acceleration_(dofs, 0.0),
      half_step_velocity_(dofs, 0.0) {
  ranges_.push_back({0, dofs});
}

void VelocityVerletIntegrator::prime(std::span<const double> q, std::span<const double> v,
                                     std::span<const double> a) {
  sequence_.check_state_sizes("prime", q.size(), v.size(), a.size());
  std::copy(a.begin(), a.end(), last_acceleration_.begin());
  last_error_ = {};
  sequence_.on_prime();
}

void VelocityVerletIntegrator::predict(double dt, std::span<double> q, std::span<double> v) {
  sequence_.check_size("predict", "q", q.size());
  sequence_.check_size("predict", "v", v.size());
  sequence_.check_distinct("predict", q, v);
  sequence_.on_predict(dt);
  over_parts(ranges_, [&](size_t b, size_t end) {
    predict_run(end - b, dt, q.data() + b, v.data() + b, half_step_velocity_.data() + b, last_acceleration_.data() + b);
    return 0.0;
  });
}

void VelocityVerletIntegrator::correct(double dt, std::span<const double> a,
                                       std::span<double> q, std::span<double> v) {
  sequence_.check_state_sizes("correct", q.size(), v.size(), a.size());
  sequence_.check_distinct("correct", q, v);
  sequence_.check_distinct("correct", q, a);
  sequence_.check_distinct("correct", v, a);
  sequence_.on_correct(dt);
  const double max_dv = over_parts(ranges_, [&](size_t b, size_t end) {
    return correct_run(end - b, dt, a.data() + b, v.data() + b, half_step_velocity_.data() + b,
                       last_acceleration_.data() + b);
  });
  last_error_ = {0.0, max_dv};
}

std::vector<double> VelocityVerletIntegrator::internal_state() const {
  sequence_.on_save();
  std::vector<double> state(StepSequence::kHeaderSize + kScalars + dofs_);
  sequence_.write_header(kind(), state.data());
  auto out = state.begin() + StepSequence::kHeaderSize;
  *out++ = last_error_.max_position_correction;
  *out++ = last_error_.max_velocity_correction;
  std::copy(last_acceleration_.begin(), last_acceleration_.end(), out);
  return state;
}

void VelocityVerletIntegrator::check_internal_state(std::span<const double> state) const {
  sequence_.check_restore(kind(), state, StepSequence::kHeaderSize + kScalars + dofs_);
}

void VelocityVerletIntegrator::restore_internal_state(std::span<const double> state) {
  sequence_.on_restore(kind(), state, StepSequence::kHeaderSize + kScalars + dofs_);
  auto in = state.begin() + StepSequence::kHeaderSize;
  last_error_.max_position_correction = *in++;
  last_error_.max_velocity_correction = *in++;
  std::copy(in, state.end(), last_acceleration_.begin());
}

}  // namespace kerf
