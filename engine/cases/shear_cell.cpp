#include "cases/shear_cell.h"

#include <cmath>
#include <numbers>
#include <random>

namespace kerf {

namespace {

BodySpec wall(const char* name, BodyKind kind, ConvexPolygon shape, double depth) {
  BodySpec b;
  b.name = name;
  b.kind = kind;
  b.shape = shape;
  b.material = &builtin_material("steel");
  b.depth = depth;
  return b;
}

}  // namespace

ShearCell make_shear_cell(const ShearCellSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A triangular lattice of touching circles, each holding one polygon a little larger than
  // its circle: neighbours whose corners point at each other start with small overlaps, so the
  // packing is jammed and dense from the first step (no long compaction before measuring).
  const double r_max = 0.6 * spec.grain_size;
  const double spacing = 2.0 * r_max;
  const double pitch = std::sqrt(3.0) * r_max;  // between rows
  // Roughly square: columns along x, rows along y.
  const int columns = std::max(2, static_cast<int>(std::ceil(std::sqrt(spec.grains))));
  const int rows = (spec.grains + columns - 1) / columns;
  const double length = columns * spacing;
  const double height = (rows - 1) * pitch + spacing;
  const double depth = spec.grain_size;

  ShearCell cell;
  cell.options.integrator = spec.integrator;
  cell.options.time_step = spec.time_step;
  if (spec.periodic) cell.options.window = {0.0, length};
  // Walls longer than the window, so that the nearest image of a wall covers every grain.
  const double margin = 4 * spacing;
  cell.bodies.push_back(wall("floor", BodyKind::kFixed,
                             rectangle({-margin, -spacing}, {length + margin, 0.0}), depth));
  // Without periodicity the top wall fits between the side walls and does not slide.
  const double top_lo = spec.periodic ? -margin : 0.05 * r_max;
  const double top_hi = spec.periodic ? length + margin : length + 0.5 * spacing;
  BodySpec top = wall("top wall", spec.load_controlled ? BodyKind::kLoadControlled : BodyKind::kPrescribed,
                      rectangle({top_lo, height + 1e-3 * spacing}, {top_hi, height + spacing}), depth);
  top.velocity = {spec.periodic ? spec.wall_speed : 0.0, 0.0};
  top.load_axis = Axis::kY;
  top.load = -spec.pressure * length * depth;
  // The top wall's y-inertia: a steel strip as long as the window and one spacing thick.
  top.load_mass = 7880.0 * length * spacing * depth;
  cell.bodies.push_back(top);
  if (!spec.periodic) {
    cell.bodies.push_back(wall("left wall", BodyKind::kFixed, rectangle({-spacing - 0.05 * r_max, 0.0}, {-0.05 * r_max, 2 * height}), depth));
    // Odd rows are offset by half a spacing, so the right wall stands half a spacing further.
    const double right = length + 0.5 * spacing + 0.05 * r_max;
    cell.bodies.push_back(wall("right wall", BodyKind::kFixed, rectangle({right, 0.0}, {right + spacing, 2 * height}), depth));
  }
  cell.first_grain = static_cast<int>(cell.bodies.size());
  for (int k = 0; k < spec.grains; ++k) {
    const int row = k / columns, column = k % columns;
    const int sides = 5 + static_cast<int>(u(rng) * 4);  // 5..8
    const double r = r_max * (1.0 + 0.04 * u(rng));
    const double shift = row % 2 == 0 ? 0.5 : 1.0;  // alternate rows offset by half a spacing
    const Vec2 center{(column + shift) * spacing, r_max + row * pitch};
    std::vector<Vec2> v;
    const double turn = 2 * std::numbers::pi * u(rng);
    for (int s = 0; s < sides; ++s) {
      const double a = turn + 2 * std::numbers::pi * (s + 0.3 * (u(rng) - 0.5)) / sides;
      v.push_back(center + Vec2{r * std::cos(a), r * std::sin(a)});
    }
    BodySpec g;
    g.name = "grain " + std::to_string(k);
    g.kind = BodyKind::kFree;
    g.shape = ConvexPolygon::trusted(v);
    g.material = &builtin_material("SiC");
    g.depth = 2 * r;
    g.stiffness_size = 2 * r;
    g.velocity = {u(rng) - 0.5, u(rng) - 0.5};
    cell.bodies.push_back(g);
  }
  return cell;
}

}  // namespace kerf
