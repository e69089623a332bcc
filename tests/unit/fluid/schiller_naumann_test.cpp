// Schiller-Naumann drag (docs/model.md section 3): on a strip of height dy and depth d the drag
// is 12 eta v (1 + 0.15 Re^0.687) dy with Re = rho_f |v| d / eta. Checked on a grain in fluid
// at rest (uniform slip: exact), against the flat plate (a ratio of 24 / (c_d Re) times the
// correction), and on a sheared grain against a direct quadrature with the correction's factor
// taken at the RMS slip.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "physics/fluid/fluid_forces.h"

namespace kerf {
namespace {

constexpr double kSide = 12.8e-6;
const SlurryProperties kSlurry{};  // eta 0.06 Pa s, rho_f 1120 kg/m^3, c_d 1.1

std::array<Vec2, 4> square(Vec2 c) {
  const double h = kSide / 2;
  return {Vec2{c.x - h, c.y - h}, Vec2{c.x + h, c.y - h}, Vec2{c.x + h, c.y + h}, Vec2{c.x - h, c.y + h}};
}

FluidLoad load(const CouetteFlow& flow, Vec2 centre, Vec2 velocity, DragLaw law) {
  FluidModel m;
  m.drag_law = law;
  return fluid_forces(square(centre), centre, velocity, 0.0, kSide, flow, kSlurry, m);
}

double reynolds(double v) { return kSlurry.density * std::abs(v) * kSide / kSlurry.viscosity; }

TEST(SchillerNaumann, UniformSlipIsTheDragLaw) {
  const CouetteFlow still{0.0, 100e-6, 0.0};  // fluid at rest
  const Vec2 c{0.0, 50e-6};
  for (double v : {0.1, 1.0, 3.0, -2.0}) {
    SCOPED_TRACE(v);
    const double expected = -12.0 * kSlurry.viscosity * v * kSide * (1.0 + 0.15 * std::pow(reynolds(v), 0.687));
    const FluidLoad f = load(still, c, {v, 0.0}, DragLaw::kSchillerNaumann);
    EXPECT_NEAR(f.drag_x, expected, 1e-12 * std::abs(expected));
    EXPECT_NEAR(f.torque, 0.0, 1e-12 * std::abs(expected) * kSide);
    // Against the flat plate: 24 / (c_d Re) (1 + 0.15 Re^0.687), ~25 at Re = 1.
    const double ratio = f.drag_x / load(still, c, {v, 0.0}, DragLaw::kFlatPlate).drag_x;
    const double re = reynolds(v);
    EXPECT_NEAR(ratio, 24.0 / (1.1 * re) * (1.0 + 0.15 * std::pow(re, 0.687)), 1e-10 * ratio);
  }
}

// A sheared grain: the slip is linear over its height; force and torque are the strip integrals
// of 12 eta v with the correction at the RMS slip, here summed by the midpoint rule.
TEST(SchillerNaumann, ShearedGrainIsTheStripIntegral) {
  const CouetteFlow flow{0.0, 60e-6, 10.0};
  const Vec2 c{0.0, 25e-6};
  const double vx = 3.0;
  const double g = flow.shear_rate(), v_c = flow.u(c.y) - vx;
  const int n = 200000;
  double sum_v = 0.0, sum_sv = 0.0, sum_vv = 0.0;
  for (int k = 0; k < n; ++k) {
    const double s = -kSide / 2 + (k + 0.5) * kSide / n, v = v_c + g * s;
    sum_v += v * kSide / n;
    sum_sv += s * v * kSide / n;
    sum_vv += v * v / n;
  }
  const double factor = 12.0 * kSlurry.viscosity * (1.0 + 0.15 * std::pow(reynolds(std::sqrt(sum_vv)), 0.687));
  const FluidLoad f = load(flow, c, {vx, 0.0}, DragLaw::kSchillerNaumann);
  EXPECT_NEAR(f.drag_x, factor * sum_v, 1e-8 * std::abs(factor * sum_v));
  EXPECT_NEAR(f.torque, -factor * sum_sv, 1e-6 * std::abs(factor * sum_sv));
}

}  // namespace
}  // namespace kerf
