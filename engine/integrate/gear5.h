// The fifth-order Gear predictor-corrector for second-order equations (six stored values per
// degree of freedom), as in Allen & Tildesley, "Computer Simulation of Liquids", after Gear,
// "Numerical Initial Value Problems in Ordinary Differential Equations" (1971).
//
// Per degree of freedom it carries the scaled derivatives r_k = dt^k/k! d^k q/dt^k, k = 0..5.
// r0 and r1 are the world's own q and v (r1 = dt v is used as v, so the world's arrays stay
// the only copy of the state); r2..r5 are kept here. A step:
//   predict:  the Taylor step r_k += sum_{j>k} C(j,k) r_j (Pascal's triangle);
//   correct:  delta = dt^2/2 a_new - r2_predicted, r_k += c_k delta, with
//             c = 3/16, 251/360, 1, 11/18, 1/6, 1/60.
// This is Gear's corrector set for six values with c0 = 3/16, the one Gear and Allen &
// Tildesley give for forces that depend on velocities; c0 = 3/20 is the set for forces of
// positions only. Here contact damping and fluid drag depend on velocities, so 3/16. (Measured
// on the oscillators of convergence_test: with damping both sets are fifth order with the same
// error and the same stability limit; without damping 3/20 is more accurate.)
//
// Stability shrinks with damping (measured): on x'' = -w^2 x - 2 zeta w x' the step is stable up to
// w dt ~ 0.47 (zeta = 0), 0.33 (0.2), 0.15 (0.5), 0.08 (0.9). Contacts switching on and off
// change a abruptly, so in a granular run the fifth order holds only between such events.
//
// A change of dt between steps is allowed: the stored r_k are rescaled by (dt_new/dt_old)^k
// before the predictor (Nordsieck-style; exact for the stored polynomial). A single change
// costs no accuracy; a dt that changes at every step lowers the order from 5 to 4, the
// corrector being that of a constant step. The dt passed to correct() must be the one of the
// predict() it completes.
#pragma once

#include <span>
#include <vector>

#include "integrate/integrator.h"
#include "integrate/step_sequence.h"

namespace kerf {

class Gear5Integrator final : public Integrator {
 public:
  explicit Gear5Integrator(size_t dofs);

  IntegratorKind kind() const override { return IntegratorKind::kGear5; }
  size_t size() const override { return dofs_; }
  // r2 = dt^2/2 a (scaled at the first predict(), when dt is known), r3 = r4 = r5 = 0, as in
  // Allen & Tildesley. That start is not consistent where the third derivative is not 0 at
  // t = 0 (a velocity-dependent force, or a spring with v != 0): the error dt^3/6 d3 in r3
  // leaves an offset of O(dt^2) in q and v that the corrector never removes, so the global
  // error is then O(dt^2), not O(dt^5) (convergence_test measures both).
  void prime(std::span<const double> q, std::span<const double> v,
             std::span<const double> a) override;
  // The consistent start, for callers that know the third to fifth time derivatives of q at
  // t = 0 (unscaled, like a); the global error is then O(dt^5).
  void prime_with_higher_derivatives(std::span<const double> a, std::span<const double> d3,
                                     std::span<const double> d4, std::span<const double> d5);
  void predict(double dt, std::span<double> q, std::span<double> v) override;
  void correct(double dt, std::span<const double> a, std::span<double> q,
               std::span<double> v) override;
  // max |c0 delta| (position) and max |c1 delta / dt| (velocity) of the last correct().
  StepErrorEstimate last_error() const override { return last_error_; }
  void restrict_to(DofRanges ranges) override { ranges_ = std::move(ranges); }
  // [header, dt the r_k are scaled with, last error, r2..., r3..., r4..., r5...].
  std::vector<double> internal_state() const override;
  void check_internal_state(std::span<const double> state) const override;
  void restore_internal_state(std::span<const double> state) override;

 private:
  // Brings r2..r5 to the scaling of dt.
  void rescale_to(double dt);

  size_t dofs_;
  DofRanges ranges_;  // what predict and correct step (all by default)
  StepSequence sequence_;
  // Structure of arrays, one contiguous array per derivative, for plain vectorisable loops.
  std::vector<double> r2_, r3_, r4_, r5_;
  // The dt that r2..r5 are scaled with; 0 right after prime(), when r2..r5 hold the plain
  // derivatives a, d3, d4, d5 (no dt^k/k!).
  double scaled_dt_ = 0.0;
  StepErrorEstimate last_error_;
};

}  // namespace kerf
