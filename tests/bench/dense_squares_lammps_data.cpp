// kerf-dense-squares-data N [SEED]: writes the dense benchmark packing of N squares as a LAMMPS
// data file on standard output (the example's rounded squares: edge 4, rounding radius 0.25),
// so that tests/bench/peer_lammps.sh runs LAMMPS on the packing kerf-bench's BM_DenseSquares runs.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "cases/dense_squares.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: kerf-dense-squares-data SQUARES [SEED] > data.squares\n";
    return 2;
  }
  try {
    kerf::DenseSquaresSpec spec;
    spec.squares = std::stoi(argv[1]);
    if (argc == 3) spec.seed = std::stoull(argv[2]);
    const kerf::DenseSquares packing = kerf::make_dense_squares(spec);
    kerf::write_lammps_data(packing, spec, 4.0, 0.25, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "kerf-dense-squares-data: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
