// The periodic seam (docs/model.md section 1: the window is periodic in x). A contact must not
// know where the seam is: pairs interact through the nearest image, positions wrap into
// [x_lo, x_lo + length), and contact histories survive both the wrap and pair-list rebuilds.
//
// Walls in a periodic window are made longer than the window (here twice as long), so that
// the nearest image of a wall covers every grain, as engine/cases does: a wall is one body,
// and a floor exactly one window long would leave a grain on the seam half over its end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::pressed_wall;
using testing::rect;
using testing::wall;

std::string name_of(const ::testing::TestParamInfo<IntegratorKind>& param_info) {
  return std::string(integrator_name(param_info.param));
}

// ---- (a) the same oblique impact away from the seam and across it -------------------------

// A square (side d) lands on a flat floor at v = (10, -1) m/s with friction (SiC on steel, mu
// 0.7); friction turns it onto its leading corner, and it stays in contact for the whole
// 400-step run (396 steps). On the seam the centroid starts 0.1 um left of x_lo + length, so
// the body wraps ~40 steps in, while in contact (357 contact steps after the wrap), and the
// contact straddles the seam all along.
struct SeamImpact {
  static constexpr double kSide = 12.8e-6;
  PeriodicWindow window{-37e-6, 150e-6};  // x_lo != 0 on purpose

  std::vector<BodySpec> bodies(double x) const {
    BodySpec g = grain("square", rect({x - kSide / 2, 1e-9}, {x + kSide / 2, kSide + 1e-9}), kSide,
                       {10.0, -1.0});
    // Twice the window long, centred on the window: covers a grain anywhere in it.
    BodySpec f = wall("floor", rect({window.x_lo - window.length / 2, -2 * kSide},
                                    {window.x_lo + 1.5 * window.length, 0.0}), kSide);
    f.contact_length = kSide / std::sqrt(2.0);
    return {g, f};
  }
};

struct Sample {
  Vec2 displacement;  // from the start, x by the minimum image
  double angle;
  Vec2 velocity;
  double spin;
  bool touching;
  double normal_force, tangential_force;
  Vec2 point_offset;  // contact point relative to the grain's centroid, x by the minimum image
};

std::vector<Sample> trajectory(IntegratorKind integrator, double x0, int steps, int* wraps) {
  const SeamImpact s;
  WorldOptions o;
  o.integrator = integrator;
  o.window = s.window;
  World w(s.bodies(x0), o);
  const Vec2 start = w.position(0);
  std::vector<Sample> out;
  *wraps = 0;
  double last_x = start.x;
  for (int n = 0; n < steps; ++n) {
    w.step();
    const Vec2 p = w.position(0);
    if (std::abs(p.x - last_x) > 0.5 * s.window.length) ++*wraps;
    last_x = p.x;
    Sample smp{{s.window.minimum_image(p.x - start.x), p.y - start.y}, w.angle(0), w.velocity(0),
               w.angular_velocity(0), false, 0.0, 0.0, {}};
    for (const ContactReport& c : w.contacts()) {
      smp.touching = true;
      smp.normal_force = c.normal_force;
      smp.tangential_force = c.tangential_force;
      smp.point_offset = {s.window.minimum_image(c.point.x - p.x), c.point.y - p.y};
    }
    out.push_back(smp);
  }
  return out;
}

class SeamTest : public ::testing::TestWithParam<IntegratorKind> {};

// Relative to the start, the two runs are the same motion: positions agree to 1e-12 of the
// grain's size, velocities to 1e-12 of the impact speed. The pair frame is centred on the
// grain, so what differs between the runs is the rounding of the floor's offset and vertices,
// which lie ~1e-4 m away in that frame: ulp(1.5e-4 m) = 2.7e-20 m on a corner penetration of
// ~1e-8 m is up to ~3e-12 of the overlap area, hence forces to 1e-11 of the peak. (Measured:
// positions 1.5e-13 of d, velocities 8.6e-15 of the speed, forces 5.2e-13 of the peak.)
TEST_P(SeamTest, ImpactAcrossTheSeamMatchesTheSameImpactInTheMiddle) {
  const SeamImpact s;
  const int steps = 400;  // ~1e-7 s: the whole contact and some flight after it
  int wraps_middle = 0, wraps_seam = 0;
  const auto middle = trajectory(GetParam(), s.window.x_lo + 0.5 * s.window.length, steps, &wraps_middle);
  const auto seam = trajectory(GetParam(), s.window.x_lo + s.window.length - 0.1e-6, steps, &wraps_seam);
  EXPECT_EQ(wraps_middle, 0);
  EXPECT_EQ(wraps_seam, 1);

  double peak = 0.0;
  int touching_steps = 0, touching_after_wrap = 0;
  for (const Sample& m : middle) peak = std::max(peak, m.normal_force);
  ASSERT_GT(peak, 0.0);
  const double length_tol = 1e-12 * SeamImpact::kSide, speed_tol = 1e-12 * 10.0;
  const double force_tol = 1e-11 * peak;
  for (int n = 0; n < steps; ++n) {
    SCOPED_TRACE("step " + std::to_string(n + 1));
    const Sample& a = middle[n];
    const Sample& b = seam[n];
    ASSERT_NEAR(a.displacement.x, b.displacement.x, length_tol);
    ASSERT_NEAR(a.displacement.y, b.displacement.y, length_tol);
    ASSERT_NEAR(a.angle, b.angle, 1e-12);
    ASSERT_NEAR(a.velocity.x, b.velocity.x, speed_tol);
    ASSERT_NEAR(a.velocity.y, b.velocity.y, speed_tol);
    ASSERT_NEAR(a.spin * SeamImpact::kSide, b.spin * SeamImpact::kSide, speed_tol);
    ASSERT_EQ(a.touching, b.touching);
    ASSERT_NEAR(a.normal_force, b.normal_force, force_tol);
    ASSERT_NEAR(a.tangential_force, b.tangential_force, force_tol);
    ASSERT_NEAR(a.point_offset.x, b.point_offset.x, length_tol);
    ASSERT_NEAR(a.point_offset.y, b.point_offset.y, length_tol);
    if (a.touching) {
      ++touching_steps;
      // The seam run's centroid crossed the seam when it moved 0.1 um.
      if (b.displacement.x > 0.1e-6) ++touching_after_wrap;
    }
  }
  EXPECT_GT(touching_steps, 10);
  EXPECT_GT(touching_after_wrap, 0) << "the body must cross the seam while in contact";
}

// ---- (b) grains resting across the seam ----------------------------------------------------

// Six squares in a row fill the window (length 60 um, squares 10.01 um wide on a 10 um pitch,
// so each overlaps both neighbours by 10 nm, the last one across the seam), on a floor, under a
// top wall pressed down with 6e-5 N (1e5 Pa over the window, 10 um deep). One square straddles
// the seam. The ring of squares is symmetric: every square carries the same load, and the
// floor must carry all of it once the wall has settled (static equilibrium). Measured: top and
// floor forces 6.000000e-5 N, the straddling square 9.9997e-6 N of 1e-5, largest overlap 1e-3
// of a square's area (the lateral 10 nm).
TEST_P(SeamTest, GrainsRestingAcrossTheSeam) {
  constexpr int kSquares = 6;
  constexpr double kPitch = 10e-6, kWidth = 10.01e-6, kHeight = 10e-6, kDepth = 10e-6;
  const double length = kSquares * kPitch;
  const double load = 1e5 * length * kDepth;
  std::vector<BodySpec> bodies;
  for (int k = 0; k < kSquares; ++k) {
    const double x = -2e-6 + (k + 0.5) * kPitch;  // square 0 spans [-2.005, 8.005] um
    bodies.push_back(grain("square " + std::to_string(k),
                           rect({x - kWidth / 2, 0.0}, {x + kWidth / 2, kHeight}), kDepth));
  }
  const int floor = kSquares, top = kSquares + 1;
  bodies.push_back(wall("floor", rect({-0.5 * length, -kHeight}, {1.5 * length, 0.0}), kDepth));
  bodies.push_back(pressed_wall("top", rect({-0.5 * length, kHeight + 1e-9}, {1.5 * length, kHeight + 5e-6}),
                                kDepth, -load, 0.0));
  WorldOptions o;
  o.integrator = GetParam();
  o.window = {0.0, length};
  World w(bodies, o);

  const double t_end = 3e-6;  // ~250 t_c: the top wall's oscillation has died out
  double max_kinetic = 0.0;
  while (w.time() < t_end) {
    w.step();
    const EnergyLedger e = w.energy();
    max_kinetic = std::max(max_kinetic, e.kinetic);
    // Nothing gains energy it was not given (the load's work is the only input).
    ASSERT_LE(e.kinetic + e.stored_normal + e.stored_tangential, 1.001 * e.energy_in() + 1e-30)
        << "t = " << w.time();
  }
  EXPECT_LT(w.max_overlap_fraction(), 0.01);

  // The pair list found the contact across the seam (bodies on opposite sides of it, raw
  // positions more than half a window apart), and every neighbour contact of the ring.
  int cross_seam = 0, grain_grain = 0;
  double floor_force = 0.0, top_force = 0.0, straddling_floor_force = -1.0;
  for (const ContactReport& c : w.contacts()) {
    if (c.j < kSquares) {
      ++grain_grain;
      if (std::abs(w.position(c.i).x - w.position(c.j).x) > 0.5 * length) ++cross_seam;
    } else if (c.j == floor) {
      floor_force += c.normal_force;
      if (c.i == 0) straddling_floor_force = c.normal_force;
    } else if (c.j == top) {
      top_force += c.normal_force;
    }
  }
  EXPECT_EQ(grain_grain, kSquares);
  EXPECT_EQ(cross_seam, 1);
  // Static equilibrium: what the top wall pushes the floor carries, shared equally.
  EXPECT_NEAR(top_force, load, 1e-3 * load);
  EXPECT_NEAR(floor_force, load, 1e-3 * load);
  EXPECT_NEAR(straddling_floor_force, load / kSquares, 1e-3 * load / kSquares)
      << "the square on the seam must rest on the floor like the others";
  // And at rest, where it was: the forces balance by symmetry. Not to rounding, though: the
  // squares' top (and bottom) edges are collinear up to rounding, and the contact line of two
  // side-by-side squares then runs from a corner of the overlap to the opposite one when the
  // rounding puts one square a hair higher (and is vertical when it does not), so the lateral
  // normal tilts by up to the overlap's aspect ratio, 10 nm / 10 um = 1e-3 rad (measured
  // 0.9985e-3). The couples this makes turn every square by ~1.5e-6 rad, which moves its
  // centroid by ~h/2 * 1.5e-6 = 7e-12 m (measured 5-6e-12 m). A bound of 1e-9 m (1e-4 of a
  // square) leaves room for that and still catches a row that slides or a square pushed off
  // the seam.
  for (int k = 0; k < kSquares; ++k) {
    const double x0 = -2e-6 + (k + 0.5) * kPitch;
    EXPECT_NEAR(o.window.minimum_image(w.position(k).x - x0), 0.0, 1e-9) << "square " << k;
    EXPECT_LT(norm(w.velocity(k)), 1e-4) << "square " << k;
  }
}

// ---- (c) the tangential history ------------------------------------------------------------

// A block pressed on a long floor (a load-controlled body: load -F along y, x velocity held at
// 0.2 m/s, no rotation) slides 0.3 um across the seam. Its tangential spring first loads
// (Ft grows by k_t v dt per step) and then reaches the Coulomb cap mu Fn. With a 20 nm skin
// the pair list is rebuilt every 10 nm of travel. The same run without periodicity and with a
// skin that never needs a rebuild is the reference: the tangential force must be the same at
// every step (to 1e-9 of its largest value: only the rounding of the pair's offset differs),
// so neither a rebuild nor the wrap may reset or disturb the history. (Measured: 3642 steps,
// 51 rebuilds, the wrap, the cap reached at step 1790, largest difference 7e-15 of 9.8e-3 N.)
TEST_P(SeamTest, TangentialHistorySurvivesRebuildsAndTheWrap) {
  constexpr double kSide = 12.8e-6, kSpeed = 0.2, kLoad = 0.014;  // N: the cap binds midway
  const PeriodicWindow window{0.0, 100e-6};
  auto bodies = [&] {
    const double x = window.x_lo + window.length - 0.1e-6;
    BodySpec block = pressed_wall("block", rect({x - kSide / 2, 0.0}, {x + kSide / 2, kSide}), kSide,
                                  -kLoad, kSpeed, &testing::sic());
    block.stiffness_size = kSide;
    BodySpec f = wall("floor", rect({-0.5 * window.length, -kSide}, {1.5 * window.length, 0.0}), kSide);
    f.contact_length = kSide / std::sqrt(2.0);
    return std::vector<BodySpec>{block, f};
  };
  struct Run {
    std::vector<double> ft;
    std::vector<long long> rebuilds;
    std::vector<char> wrapped, sliding;
  };
  auto run = [&](bool periodic, double skin) {
    WorldOptions o;
    o.integrator = GetParam();
    if (periodic) o.window = window;
    o.skin = skin;
    World w(bodies(), o);
    Run r;
    double last_x = w.position(0).x;
    const double t_end = 0.3e-6 / kSpeed;
    while (w.time() < t_end) {
      w.step();
      const auto c = w.contacts();
      EXPECT_EQ(c.size(), 1u) << "the block must stay on the floor, t = " << w.time();
      r.ft.push_back(c.empty() ? 0.0 : c[0].tangential_force);
      r.sliding.push_back(!c.empty() && c[0].sliding);
      r.rebuilds.push_back(w.pair_list_stats().rebuilds);
      r.wrapped.push_back(w.position(0).x < last_x);
      last_x = w.position(0).x;
    }
    return r;
  };
  const Run periodic = run(true, 20e-9);
  const Run reference = run(false, 1e-3);
  ASSERT_EQ(periodic.ft.size(), reference.ft.size());
  EXPECT_EQ(reference.rebuilds.back(), 1) << "the reference must never rebuild";
  EXPECT_GE(periodic.rebuilds.back(), 20);
  EXPECT_EQ(std::count(periodic.wrapped.begin(), periodic.wrapped.end(), 1), 1);
  // Both regimes are crossed: the spring loads below the cap for a good part of the run, then
  // the cap binds.
  const auto first_sliding = std::find(periodic.sliding.begin(), periodic.sliding.end(), 1);
  EXPECT_GT(first_sliding - periodic.sliding.begin(), static_cast<long>(periodic.sliding.size() / 4));
  EXPECT_TRUE(periodic.sliding.back()) << "the cap must be reached within the run";

  double largest = 0.0;
  for (double f : reference.ft) largest = std::max(largest, std::abs(f));
  int events = 0;
  for (size_t n = 0; n < periodic.ft.size(); ++n) {
    ASSERT_NEAR(periodic.ft[n], reference.ft[n], 1e-9 * largest) << "step " << n + 1;
    const bool rebuilt = n > 0 && periodic.rebuilds[n] != periodic.rebuilds[n - 1];
    if (rebuilt || periodic.wrapped[n]) ++events;
  }
  EXPECT_GE(events, 21);
}

// A grain that bounces off the floor, then off a ceiling 0.1 um above it, and comes back
// starts its second floor contact with no tangential history: on that first step the spring
// holds only this step's slip, s = v_s dt, so Ft = -(k_t v_s dt + b_t v_s), with v_s the slip
// velocity of the floor against the grain at the contact point. Had the history of the first
// contact been kept, the spring would add -k_t s_old, with s_old what the first contact left
// (Cundall-Strack leaves s = -b_t v_s / k_t while the cap falls to 0 at the contact's end).
// The pair stays in the list throughout (large skin, no rebuild), so the reset can only come
// from the contact's end.
TEST_P(SeamTest, TangentialHistoryIsDroppedWhenAContactEnds) {
  constexpr double kSide = 12.8e-6;
  const PeriodicWindow window{0.0, 100e-6};
  const double x = window.x_lo + window.length - 0.1e-6;  // across the seam, for good measure
  BodySpec g = grain("square", rect({x - kSide / 2, 1e-9}, {x + kSide / 2, kSide + 1e-9}), kSide,
                     {0.3, -1.0});
  BodySpec f = wall("floor", rect({-0.5 * window.length, -kSide}, {1.5 * window.length, 0.0}), kSide);
  BodySpec c = wall("ceiling", rect({-0.5 * window.length, kSide + 0.1e-6},
                                    {1.5 * window.length, 2 * kSide}), kSide);
  f.contact_length = c.contact_length = kSide / std::sqrt(2.0);
  WorldOptions o;
  o.integrator = GetParam();
  o.window = window;
  o.skin = 5e-6;
  // Unclamped, the dashpot still pulls while the grain leaves, so friction still holds the
  // spring when the contact ends: there is history to drop (with the clamp the spring relaxes
  // to nothing with the normal force).
  o.contact.clamp_tensile_normal_force = false;
  // The dashpot fixed on k_n: at first touch it gives the normal force, and so the Coulomb cap,
  // that keeps the first step of the second contact sticking, so that its spring shows.
  o.contact.damping_sizing = DampingSizing::kNormalStiffness;
  World w({g, f, c}, o);
  const PairParameters pp = w.pair_parameters(0, 1);

  enum class Phase { kApproach, kFirstFloor, kAway } phase = Phase::kApproach;
  double s_old = 0.0;  // |tangential displacement| the first floor contact ended with
  bool checked = false;
  auto floor_contact = [&w]() -> std::optional<ContactReport> {
    for (const ContactReport& r : w.contacts()) {
      if (r.i == 0 && r.j == 1) return r;
    }
    return std::nullopt;
  };
  while (!checked && w.time() < 5e-6) {
    const Vec2 v_before = w.velocity(0);
    const double spin_before = w.angular_velocity(0);
    const double stored_before = w.energy().stored_tangential;
    w.step();
    EXPECT_EQ(w.pair_list_stats().rebuilds, 1);
    const std::optional<ContactReport> fc = floor_contact();
    if (phase == Phase::kApproach && fc) {
      phase = Phase::kFirstFloor;
    } else if (phase == Phase::kFirstFloor && !fc) {
      // The first contact just ended; what its spring held on its last step.
      s_old = std::sqrt(2.0 * stored_before / pp.tangential_stiffness);
      phase = Phase::kAway;
    } else if (phase == Phase::kAway && fc) {
      // First step of the second floor contact. Slip velocity of the floor (j) against the
      // grain (i) at the contact point, along the contact tangent; in free flight the state
      // the force was evaluated at has the velocities of the last step.
      const Vec2 t = perp(fc->normal);
      const Vec2 r = {window.minimum_image(fc->point.x - w.position(0).x), fc->point.y - w.position(0).y};
      const Vec2 grain_at_point = v_before + spin_before * perp(r);
      const double v_s = dot(-1.0 * grain_at_point, t);
      const double fresh = -(pp.tangential_stiffness * v_s * w.dt() + pp.tangential_damping * v_s);
      ASSERT_FALSE(fc->sliding) << "the cap would hide the history";
      // What a kept history would have added must be far outside the tolerance (measured
      // k_t s_old = 0.55 of the fresh force; the match is to ~1e-7, the free flight's
      // prediction being exact for Verlet and nearly so for Gear).
      ASSERT_GT(pp.tangential_stiffness * s_old, 0.2 * std::abs(fresh))
          << "the first contact left too little history for this test to tell";
      EXPECT_NEAR(fc->tangential_force, fresh, 1e-3 * std::abs(fresh));
      checked = true;
    }
  }
  EXPECT_TRUE(checked) << "the grain did not come back to the floor";
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, SeamTest,
                         ::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                         name_of);

}  // namespace
}  // namespace kerf
