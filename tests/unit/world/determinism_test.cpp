// Determinism: the same scene gives the bit-identical state (World::state_digest()), however
// often and whenever the pair list is rebuilt.
//
// Why the skin cannot matter: the skin only decides which non-touching pairs sit in the list
// besides the touching ones; the list is kept sorted by (i, j), a listed pair that does not
// overlap adds no force, and a contact's history is carried across rebuilds. So the forces,
// summed in the same order, are the same bits. The digest leaves out list entries that are not
// in contact for the same reason (world.h).
//
// The scene: 20 grains (regular 5- to 8-gons, 13-15 um, 0.02-2 um apart, moving at up to
// 2 m/s, one column on the seam) in a window
// periodic in x, on a fixed floor, under a top wall pressed down by 1e5 Pa over the window and
// dragged along x at 1 m/s (BodyKind::kLoadControlled, docs/model.md section 1's wire).
#include <gtest/gtest.h>

#include <cstdint>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "world_fixtures.h"

namespace kerf {
namespace {

using testing::grain;
using testing::PortableRandom;
using testing::pressed_wall;
using testing::rect;
using testing::regular;
using testing::wall;

constexpr int kSteps = 20000;  // ~400 t_c (3e-6 s): contacts come and go, grains wrap

struct Scene {
  std::vector<BodySpec> bodies;
  double length = 0.0;
};

Scene dense_scene() {
  constexpr int kColumns = 5, kRows = 4;
  constexpr double kMaxRadius = 7.5e-6, kGap = 0.02e-6, kDepth = 12.8e-6;
  const double cell = 2 * kMaxRadius + kGap;
  Scene s;
  s.length = kColumns * cell;
  const double height = kRows * cell;
  PortableRandom random(2013);
  for (int row = 0; row < kRows; ++row) {
    for (int column = 0; column < kColumns; ++column) {
      const double d = random.uniform(13e-6, 15e-6);
      const double slack = 0.5 * cell - 0.5 * d - 0.005e-6;
      // Column 0 sits on the seam.
      const Vec2 center{column * cell + random.uniform(-slack, slack),
                        (row + 0.5) * cell + random.uniform(-slack, slack)};
      const int sides = random.integer(5, 8);
      const double orientation = random.uniform(0.0, 2 * std::numbers::pi);
      const Vec2 velocity{random.uniform(-1.5, 1.5), random.uniform(-1.5, 1.5)};
      s.bodies.push_back(grain("grain " + std::to_string(s.bodies.size()),
                               regular(sides, 0.5 * d, center, orientation), d, velocity,
                               random.uniform(-1.0, 1.0) / d));
    }
  }
  s.bodies.push_back(wall("floor", rect({-0.5 * s.length, -kDepth}, {1.5 * s.length, 0.0}), kDepth));
  BodySpec top = pressed_wall("top", rect({-0.5 * s.length, height + 0.01e-6}, {1.5 * s.length, height + 5e-6}),
                              kDepth, -1e5 * s.length * kDepth, 1.0);
  top.velocity.y = -0.5;  // already on its way down
  s.bodies.push_back(top);
  return s;
}

struct Result {
  uint64_t digest = 0;
  long long rebuilds = 0;
  int contacts_begun = 0;   // over the run
  int top_contacts = 0;     // contact-steps with the top wall
  int wraps = 0;            // grains that crossed the seam
};

// extra_rebuilds: steps (1-based, before which) the pair list is rebuilt by hand.
Result run(IntegratorKind integrator, double skin, const std::set<int>& extra_rebuilds = {}) {
  const Scene s = dense_scene();
  WorldOptions o;
  o.integrator = integrator;
  o.window = {0.0, s.length};
  o.skin = skin;
  World w(s.bodies, o);
  Result r;
  const int top = w.body_count() - 1;
  std::set<std::pair<int, int>> live;
  for (int n = 1; n <= kSteps; ++n) {
    if (extra_rebuilds.count(n)) w.rebuild_pair_list();
    std::vector<double> x(top);
    for (int i = 0; i < top; ++i) x[i] = w.position(i).x;
    w.step();
    for (int i = 0; i < top; ++i) r.wraps += std::abs(w.position(i).x - x[i]) > 0.5 * s.length;
    std::set<std::pair<int, int>> now;
    for (const ContactReport& c : w.contacts()) {
      now.insert({c.i, c.j});
      r.contacts_begun += !live.count({c.i, c.j});
      r.top_contacts += c.j == top;
    }
    live = std::move(now);
  }
  r.digest = w.state_digest();
  r.rebuilds = w.pair_list_stats().rebuilds;
  return r;
}

std::string name_of(const ::testing::TestParamInfo<IntegratorKind>& param_info) {
  return std::string(integrator_name(param_info.param));
}

class DeterminismTest : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(DeterminismTest, SameSceneSameDigest) {
  const Result a = run(GetParam(), 0.0);
  const Result b = run(GetParam(), 0.0);
  // The scene exercises what it should: many contacts, the pressed wall, the seam.
  EXPECT_GT(a.contacts_begun, 20);
  EXPECT_GT(a.top_contacts, 0);
  EXPECT_GT(a.wraps, 0);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
}

TEST_P(DeterminismTest, SkinDoesNotChangeTheDigest) {
  const Result automatic = run(GetParam(), 0.0);  // a tenth of the smallest circumradius
  const Result thin = run(GetParam(), 0.2e-6);
  const Result thick = run(GetParam(), 3e-6);
  // The lists were rebuilt at different moments...
  EXPECT_NE(automatic.rebuilds, thin.rebuilds);
  EXPECT_NE(automatic.rebuilds, thick.rebuilds);
  EXPECT_NE(thin.rebuilds, thick.rebuilds);
  // ...and the states are the same bits.
  EXPECT_EQ(thin.digest, automatic.digest);
  EXPECT_EQ(thick.digest, automatic.digest);
}

TEST_P(DeterminismTest, ExtraRebuildsDoNotChangeTheDigest) {
  std::set<int> extra = {1, 2, 3, 500, 501, 1777, kSteps};
  for (int n = 7; n <= kSteps; n += 397) extra.insert(n);
  const Result plain = run(GetParam(), 0.0);
  const Result rebuilt = run(GetParam(), 0.0, extra);
  // Every call rebuilds (the automatic ones then come at other moments, maybe fewer).
  EXPECT_GE(rebuilt.rebuilds, 1 + static_cast<long long>(extra.size()));
  EXPECT_GT(plain.rebuilds, 1) << "the automatic rebuilds must happen too";
  EXPECT_EQ(rebuilt.digest, plain.digest);
}

// The pinned digests of this scene after kSteps steps: the one sanctioned number taken from the
// program's own output. They change whenever the physics, the integrators, the time-step rule,
// the digest's layout or the scene change: update them deliberately, in the same commit as the
// change, and say why in its message. Re-pinned when the Coulomb cap's spring reset changed
// (the spring alone now holds the cap), and when the integrators stopped stepping fixed bodies
// (every position and velocity the same bits; only the integrators' stored accelerations of
// fixed bodies, signed zeros, changed), and when the overlap kernel's clip became the one-walk
// clip of convex_clip.h (the same polygons to ~1e-13, other last bits; kerf-model-2), and when
// the dashpot came to be sized on each contact's own stiffness (kerf-model-3: other forces,
// another trajectory). Built with -ffp-contract=off (the project's rule, so that every build
// type rounds the same); libm's sin/cos enter through the scene's vertices, so a different
// libm may differ.
TEST(DeterminismPinned, Gear5Digest) {
  EXPECT_EQ(run(IntegratorKind::kGear5, 0.0).digest, 0x52b43f46d2fec5ffull);
}

TEST(DeterminismPinned, VelocityVerletDigest) {
  EXPECT_EQ(run(IntegratorKind::kVelocityVerlet, 0.0).digest, 0x560c656df091b2eaull);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, DeterminismTest,
                         ::testing::Values(IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet),
                         name_of);

}  // namespace
}  // namespace kerf
