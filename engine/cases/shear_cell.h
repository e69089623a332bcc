// The dense periodic shear cell: N polygon grains between a fixed floor and a top wall that
// is pressed down by a load and dragged along x, in a window periodic in x. No fluid, no
// fracture. It is the many-body case of the accuracy report and of the benchmarks.
#pragma once

#include <cstdint>
#include <vector>

#include "world/world.h"

namespace kerf {

struct ShearCellSpec {
  int grains = 40;
  uint64_t seed = 1;
  double grain_size = 12.8e-6;  // m: grain circumradius is half of this, +-20 %
  double wall_speed = 1.0;      // m/s, the top wall's prescribed x velocity
  double pressure = 1e5;        // Pa, on the top wall (load = pressure * window * depth)
  bool periodic = true;         // false: fixed side walls close the cell instead
  bool load_controlled = true;  // false: the top wall is prescribed (no load control)
  IntegratorKind integrator = IntegratorKind::kVelocityVerlet;
  double time_step = 0.0;       // 0: automatic
};

struct ShearCell {
  std::vector<BodySpec> bodies;
  WorldOptions options;
  int first_grain = 0;  // grains are bodies [first_grain, first_grain + grains)
};

ShearCell make_shear_cell(const ShearCellSpec& spec);

}  // namespace kerf
