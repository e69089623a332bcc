// The dense benchmark packing: N equal squares stacked like bricks (each row shifted by half a
// square) in a window periodic in x, between a fixed floor and a fixed ceiling that press the
// stack by a small overlap at every face. Every square touches its two row neighbours and two
// squares above and two below (or the wall): three contacts per square at every size, which
// is what a cost per body-step must hold constant to compare sizes and codes. It is the
// kerf side of the benchmark against LAMMPS' 2D body example (tests/bench/peer_lammps.sh),
// which is built from the same packing (write_lammps_data).
#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

#include "world/world.h"

namespace kerf {

struct DenseSquaresSpec {
  int squares = 128;
  uint64_t seed = 1;
  double side = 10e-6;            // m
  double overlap_fraction = 0.01; // of the side, at every face and at the walls, at t = 0
  double agitation = 0.02;        // m/s: initial velocities uniform in +-agitation per axis
};

struct DenseSquares {
  std::vector<BodySpec> bodies;  // floor, ceiling, then the squares
  WorldOptions options;
  int first_square = 2;
  int columns = 0, rows = 0;
  double length = 0.0, height = 0.0;  // the window, and the gap between the walls, m
};

// Columns and rows of a stack of n squares: the smallest divisor of n at or above sqrt(n)
// columns, so that 32 = 8 x 4, 128 = 16 x 8, 4096 = 64 x 64. Throws std::invalid_argument
// naming the field when the stack would have fewer than 3 columns (a square would meet the
// same neighbour on both sides across the seam) or fewer than 2 rows.
DenseSquares make_dense_squares(const DenseSquaresSpec& spec);

// The same packing as a LAMMPS data file for `atom_style body rounded/polygon 1 6`: squares of
// edge `edge` rounded by `rounding_radius` (the Bodies section's last value is its diameter),
// scaled so that a kerf square's side is the rounded square's extent edge + 2 r, with masses 1.
// Returns the scale (LAMMPS length per metre).
double write_lammps_data(const DenseSquares& packing, const DenseSquaresSpec& spec, double edge,
                         double rounding_radius, std::ostream& out);

}  // namespace kerf
