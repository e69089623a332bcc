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
  void add_forces(std::span<const double> q, std::span<const double> v, std::span<double> force,
                  double dt, EnergyLedger& ledger) const;

 private:
  struct Load {
    size_t dof;    // index into q, v, force
    double force;  // N, along +axis
  };
  std::vector<Load> loads_;
};

}  // namespace kerf
