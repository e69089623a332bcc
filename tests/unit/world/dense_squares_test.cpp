// The dense benchmark packing holds three contacts per square at every size, stays jammed
// (no square sinks into another), and writes a LAMMPS data file of the same packing.
#include "cases/dense_squares.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace kerf {
namespace {

struct Settled {
  double contacts_per_square = 0.0;
  double max_overlap_fraction = 0.0;
};

Settled settle(int squares, int steps) {
  DenseSquaresSpec spec;
  spec.squares = squares;
  const DenseSquares packing = make_dense_squares(spec);
  World world(packing.bodies, packing.options);
  for (int k = 0; k < steps; ++k) world.step();
  return {static_cast<double>(world.contacts().size()) / squares, world.max_overlap_fraction()};
}

TEST(DenseSquaresTest, StackShapes) {
  DenseSquaresSpec spec;
  for (auto [n, c, r] : {std::tuple{32, 8, 4}, {128, 16, 8}, {512, 32, 16}, {4096, 64, 64}}) {
    spec.squares = n;
    const DenseSquares p = make_dense_squares(spec);
    EXPECT_EQ(p.columns, c) << n;
    EXPECT_EQ(p.rows, r) << n;
    EXPECT_EQ(static_cast<int>(p.bodies.size()) - p.first_square, n);
  }
}

// 2 rows x 2 columns would meet one neighbour twice across the seam; 7 is one row.
TEST(DenseSquaresTest, RefusesStacksThatCannotHoldThreeContacts) {
  DenseSquaresSpec spec;
  for (int n : {4, 7, 0}) {
    spec.squares = n;
    try {
      make_dense_squares(spec);
      FAIL() << n;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("squares = " + std::to_string(n)), std::string::npos)
          << e.what();
    }
  }
}

// Each square: one row neighbour counted once per pair (1), two below (2 per square, the
// bottom row's floor contact and the top row's ceiling contact standing in for them): 3 N.
TEST(DenseSquaresTest, ThreeContactsPerSquareAtEverySize) {
  const Settled small = settle(32, 2000);
  const Settled large = settle(512, 2000);
  EXPECT_NEAR(small.contacts_per_square, 3.0, 0.05);
  EXPECT_NEAR(large.contacts_per_square, 3.0, 0.05);
  // In balance from the first step: the deepest overlap stays within 20 % of the 1 % of a
  // square's area that every face started at (walls softer than the squares let the end rows
  // sink to 2.5 % and more, and the stack rings at metres per second).
  EXPECT_LT(small.max_overlap_fraction, 0.012);
  EXPECT_LT(large.max_overlap_fraction, 0.012);
}

TEST(DenseSquaresTest, LammpsDataHasEveryBodyInTheBox) {
  DenseSquaresSpec spec;
  spec.squares = 32;
  const DenseSquares p = make_dense_squares(spec);
  std::ostringstream out;
  const double scale = write_lammps_data(p, spec, 4.0, 0.25, out);
  EXPECT_DOUBLE_EQ(scale, 4.5 / spec.side);
  std::istringstream in(out.str());
  std::string line;
  int atoms = 0, bodies = 0;
  bool in_atoms = false;
  const double xhi = p.length * scale, yhi = p.height * scale;
  while (std::getline(in, line)) {
    if (line == "Atoms") { in_atoms = true; continue; }
    if (line == "Bodies") { in_atoms = false; continue; }
    std::istringstream f(line);
    if (in_atoms) {
      int id, type, flag;
      double mass, x, y, z;
      if (!(f >> id >> type >> flag >> mass >> x >> y >> z)) continue;
      ++atoms;
      EXPECT_GE(x, 0.0);
      EXPECT_LT(x, xhi);
      EXPECT_GT(y, 0.0);
      EXPECT_LT(y, yhi);
    } else if (line.find(" 1 19") != std::string::npos) {
      ++bodies;
    }
  }
  EXPECT_EQ(atoms, 32);
  EXPECT_EQ(bodies, 32);
}

}  // namespace
}  // namespace kerf
