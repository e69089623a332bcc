// Velocity Verlet (kick-drift-kick), symplectic and second order for forces of positions only.
//
//   predict:  v_half = v + a_old dt/2;  q += v_half dt;  v = v_half + a_old dt/2
//   correct:  v = v_half + a_new dt/2;  a_old = a_new
//
// The v left by predict() is the estimate of v(t + dt) at which velocity-dependent forces
// (damping, fluid drag) are evaluated: an explicit Euler estimate, v(t) + a_old dt, with a
// local error O(dt^2). Evaluating those forces at v_half instead (an O(dt) error) would make
// the scheme first order in them; with this estimate the velocity-dependent terms keep the
// global order 2 (convergence_test), but the step is no longer symplectic or
// time-reversible when forces depend on velocities. The dt may change from step to step.
#pragma once

#include <span>
#include <vector>

#include "integrate/integrator.h"
#include "integrate/step_sequence.h"

namespace kerf {

class VelocityVerletIntegrator final : public Integrator {
 public:
  explicit VelocityVerletIntegrator(size_t dofs);

  IntegratorKind kind() const override { return IntegratorKind::kVelocityVerlet; }
  size_t size() const override { return dofs_; }
  void prime(std::span<const double> q, std::span<const double> v,
             std::span<const double> a) override;
  void predict(double dt, std::span<double> q, std::span<double> v) override;
  void correct(double dt, std::span<const double> a, std::span<double> q,
               std::span<double> v) override;
  // Position: 0 (Verlet never corrects it). Velocity: max |v_corrected - v_estimate|
  // = max |a_new - a_old| dt/2 of the last correct().
  StepErrorEstimate last_error() const override { return last_error_; }
  void restrict_to(DofRanges ranges) override { ranges_ = std::move(ranges); }
  // [header, last error, a_old...].
  std::vector<double> internal_state() const override;
  void check_internal_state(std::span<const double> state) const override;
  void restore_internal_state(std::span<const double> state) override;

 private:
  size_t dofs_;
  DofRanges ranges_;  // what predict and correct step (all by default)
  StepSequence sequence_;
  std::vector<double> last_acceleration_;
  std::vector<double> half_step_velocity_;  // from predict() to correct() only
  StepErrorEstimate last_error_;
};

}  // namespace kerf
