#include "cases/dense_squares.h"

#include <cmath>
#include <iomanip>
#include <random>
#include <stdexcept>
#include <string>

namespace kerf {

namespace {

int stack_columns(int n) {
  int c = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  while (n % c != 0) ++c;
  return c;
}

// The walls are of the squares' material and take the square's a_i, so that a wall contact
// is as stiff per overlap area as a square-square one: the stack starts in balance.
BodySpec wall(const char* name, ConvexPolygon shape, double depth) {
  BodySpec b;
  b.name = name;
  b.kind = BodyKind::kFixed;
  b.shape = shape;
  b.material = &builtin_material("SiC");
  b.depth = depth;
  b.contact_length_rule = ContactLengthRule::kPartner;
  return b;
}

}  // namespace

DenseSquares make_dense_squares(const DenseSquaresSpec& spec) {
  const int n = spec.squares;
  const int columns = n > 0 ? stack_columns(n) : 0;
  const int rows = columns > 0 ? n / columns : 0;
  if (columns < 3 || rows < 2) {
    throw std::invalid_argument("dense squares: squares = " + std::to_string(n) +
                                " makes a stack of " + std::to_string(columns) + " x " +
                                std::to_string(rows) +
                                "; it needs at least 3 columns and 2 rows (e.g. 6, 8, 32, 128)");
  }
  if (!(spec.overlap_fraction > 0.0 && spec.overlap_fraction < 0.1)) {
    throw std::invalid_argument("dense squares: overlap_fraction = " +
                                std::to_string(spec.overlap_fraction) + " is outside (0, 0.1)");
  }
  const double s = spec.side;
  const double overlap = spec.overlap_fraction * s;
  const double pitch = s - overlap;  // between neighbours' centres, along x and along y

  DenseSquares packing;
  packing.columns = columns;
  packing.rows = rows;
  packing.length = columns * pitch;
  // Floor at y = 0, ceiling at `height`: the bottom and top rows overlap each wall by `overlap`.
  packing.height = (rows - 1) * pitch + s - 2 * overlap;
  packing.options.window = {0.0, packing.length};

  // Walls longer than the window, so that the nearest image of a wall covers every square.
  const double margin = 4 * s;
  packing.bodies.push_back(
      wall("floor", rectangle({-margin, -s}, {packing.length + margin, 0.0}), s));
  packing.bodies.push_back(wall(
      "ceiling", rectangle({-margin, packing.height}, {packing.length + margin, packing.height + s}), s));
  packing.first_square = static_cast<int>(packing.bodies.size());

  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const int row = k / columns, column = k % columns;
    // Odd rows shifted by half a square: each square rests on two below it (the brick bond).
    const double x = (column + 0.5 + 0.5 * (row % 2)) * pitch;
    const double y = s / 2 - overlap + row * pitch;
    BodySpec b;
    b.name = "square " + std::to_string(k);
    b.kind = BodyKind::kFree;
    b.shape = rectangle({x - s / 2, y - s / 2}, {x + s / 2, y + s / 2});
    b.material = &builtin_material("SiC");
    b.depth = s;
    b.stiffness_size = s;
    b.velocity = {spec.agitation * u(rng), spec.agitation * u(rng)};
    packing.bodies.push_back(b);
  }
  return packing;
}

double write_lammps_data(const DenseSquares& packing, const DenseSquaresSpec& spec, double edge,
                         double rounding_radius, std::ostream& out) {
  const double scale = (edge + 2 * rounding_radius) / spec.side;
  const int n = spec.squares;
  out << std::setprecision(17);
  out << "kerf dense squares: " << packing.columns << " x " << packing.rows
      << " rounded squares in a brick bond, periodic in x, between walls at y = 0 and "
      << packing.height * scale << "\n\n";
  out << n << " atoms\n" << n << " bodies\n1 atom types\n";
  out << "0 " << packing.length * scale << " xlo xhi\n";
  out << "0 " << packing.height * scale << " ylo yhi\n";
  out << "-0.5 0.5 zlo zhi\n\nAtoms\n\n";
  for (int k = 0; k < n; ++k) {
    const BodySpec& b = packing.bodies[packing.first_square + k];
    Vec2 c = centroid(b.shape.vertices());
    // Wrapped into the periodic box, as LAMMPS requires.
    if (c.x >= packing.length) c.x -= packing.length;
    out << k + 1 << " 1 1 1 " << c.x * scale << " " << c.y * scale << " 0\n";
  }
  // Moments of a unit-mass square of edge `edge` (Izz = m L^2 / 6); Ixx, Iyy do not enter in 2D.
  const double h = edge / 2;
  out << "\nBodies\n\n";
  for (int k = 0; k < n; ++k) {
    out << k + 1 << " 1 19\n4\n1 1 " << edge * edge / 6 << " 0 0 0\n";
    out << -h << " " << -h << " 0\n" << -h << " " << h << " 0\n";
    out << h << " " << h << " 0\n" << h << " " << -h << " 0\n";
    out << 2 * rounding_radius << "\n";
  }
  return scale;
}

}  // namespace kerf
