// Load control (docs/model.md section 1): a constant force along one axis on each
// load-controlled body (the wire pushed down by the lapping pressure), and the work it does.
// Allocated only when a scene has such a body.
#pragma once

#include <span>
#include <vector>

#include "world/body.h"
#include "world/energy_ledger.h"

namespace kerf {

class LoadControl {
 public:
  LoadControl(const std::vector<BodySpec>& bodies, int n);
  void add_forces(std::span<double> force) const;
  // The work of a step: the load times the path its dof made, exactly (a constant force's
  // work is F dq, whatever the integrator), from the positions before the step (note them
  // with begin_step) to those after it.
  void begin_step(std::span<const double> q);
  void tally_work(std::span<const double> q, EnergyLedger& ledger) const;

 private:
  struct Load {
    size_t dof;    // index into q, v, force
    double force;  // N, along +axis
    double q_before = 0.0;  // the dof's position at the start of the step
  };
  std::vector<Load> loads_;
};

}  // namespace kerf
