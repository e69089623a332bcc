// Time integrators for the rigid-body degrees of freedom of a world.
//
// The world keeps every degree of freedom (x, y and phi of each body) in flat arrays q (positions),
// v (velocities) and a (accelerations); a degree of freedom that is fixed or prescribed simply
// has a = 0 and keeps its velocity. A step is always:
//
//   integrator.predict(dt, q, v);        // q, v now hold the state at which forces are evaluated
//   ... world computes a(q, v) ...        // forces may depend on velocities (damping, fluid)
//   integrator.correct(dt, a, q, v);     // q, v now hold the state at t + dt
//
// `prime(a)` is called once before the first step with the accelerations at t = 0.
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "integrate/dof_ranges.h"

namespace kerf {

enum class IntegratorKind {
  kGear5,           // fifth-order Gear predictor-corrector (six stored derivatives)
  kVelocityVerlet,  // symplectic, second order
};

std::string_view integrator_name(IntegratorKind kind);

// What an integrator says about its own error in the step just taken.
struct StepErrorEstimate {
  double max_position_correction = 0.0;  // max |corrected - predicted| position, m or rad
  double max_velocity_correction = 0.0;  // max |corrected - predicted| velocity, m/s or rad/s
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual IntegratorKind kind() const = 0;
  // Number of degrees of freedom; fixed at construction.
  virtual size_t size() const = 0;
  // Accelerations at t = 0, before the first step.
  virtual void prime(std::span<const double> q, std::span<const double> v,
                     std::span<const double> a) = 0;
  virtual void predict(double dt, std::span<double> q, std::span<double> v) = 0;
  virtual void correct(double dt, std::span<const double> a, std::span<double> q,
                       std::span<double> v) = 0;
  virtual StepErrorEstimate last_error() const = 0;
  // From now on step only these degrees of freedom (all by default). The rest must stay at
  // rest with zero acceleration (fixed bodies): they are left exactly as they are.
  virtual void restrict_to(DofRanges ranges) = 0;
  // Everything beyond q and v that the next step depends on (Gear's higher derivatives,
  // Verlet's last acceleration), for checkpoints that resume bit-identically.
  virtual std::vector<double> internal_state() const = 0;
  // Throws std::invalid_argument naming the entry when `state` is not one this integrator
  // saved (its size, kind, degrees of freedom, a value that is not finite), and changes
  // nothing: a checkpoint is checked whole before any of it is restored.
  virtual void check_internal_state(std::span<const double> state) const = 0;
  // check_internal_state, then the state restored.
  virtual void restore_internal_state(std::span<const double> state) = 0;

  // Who runs predict's and correct's loops: by default the caller, over each range whole. A
  // world with threads of the step has each thread step its own bodies' degrees of freedom
  // (world/step_threads.h). Every loop goes element by element and its only reduction is a
  // max, so any split gives the same bits. A runner calls `part` on pieces that cover
  // `ranges` exactly once, each within one range, and returns the largest value it returned.
  using Part = std::function<double(size_t begin, size_t end)>;
  using PartRunner = std::function<double(const DofRanges& ranges, const Part& part)>;
  void run_parts_with(PartRunner runner) { runner_ = std::move(runner); }

 protected:
  double over_parts(const DofRanges& ranges, const Part& part) const {
    if (runner_) return runner_(ranges, part);
    double largest = 0.0;
    for (const DofRange& r : ranges) largest = std::max(largest, part(r.begin, r.end));
    return largest;
  }

 private:
  PartRunner runner_;
};

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, size_t dofs);

}  // namespace kerf
