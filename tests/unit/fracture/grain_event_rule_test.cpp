// The grain's event rule (physics/fracture/grain_event_rule.h), fed load histories whose
// events are known: a slow load cycle fires once at its peak, a plateau's noise never fires,
// an unloaded and reloaded grain fires again, and a grain sliding at a constant load above
// F_crit chips once per fragment length.
#include "physics/fracture/grain_event_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace kerf {
namespace {

constexpr double kCritical = 0.03;

// The fragment's span along the surface for a force: 2 lc with lc = 13.75 um N^-0.85 F^0.85.
double span(double force) { return 2.0 * 13.75e-6 * std::pow(force, 0.85); }
Vec2 slide(Vec2 from, Vec2 to) { return to - from; }

struct Fired {
  int step;
  GrainEvent event;
};

// Feeds loads (at points along x) and collects the events.
std::vector<Fired> feed(GrainEventRule& rule, const std::vector<double>& loads, const std::vector<double>& xs) {
  std::vector<Fired> out;
  for (size_t k = 0; k < loads.size(); ++k) {
    const GrainLoad l{loads[k], {xs.empty() ? 0.0 : xs[k], 0.0}, {0.0, 1.0}};
    if (auto e = rule.update(l, span, slide)) out.push_back({static_cast<int>(k), *e});
  }
  return out;
}

// A small deterministic ripple of relative size `amplitude` (a rough plateau).
double ripple(int k, double amplitude) { return amplitude * std::sin(0.7 * k) * std::cos(0.13 * k); }

TEST(GrainEventRule, SlowLoadCycleFiresOnceAtItsPeak) {
  GrainEventRule rule({kCritical, 0.01});
  std::vector<double> loads;
  const int n = 20000;
  for (int k = 0; k <= n; ++k) {
    const double shape = std::sin(std::numbers::pi * k / n);  // 0 -> 2 F_crit -> 0
    loads.push_back(2.0 * kCritical * shape * (1.0 + ripple(k, 0.002)));
  }
  const std::vector<Fired> events = feed(rule, loads, {});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].event.force, 2.0 * kCritical, 0.005 * 2.0 * kCritical);
  EXPECT_FALSE(events[0].event.after_slide);
  // It fires on the way down, once the load is h below the peak.
  EXPECT_GT(events[0].step, n / 2);
  EXPECT_LT(loads[events[0].step], 0.99 * events[0].event.force);
}

TEST(GrainEventRule, NoEventBelowTheThresholdNorOnANoisyPlateauAfterOne) {
  GrainEventRule below({kCritical, 0.01});
  std::vector<double> low;
  for (int k = 0; k < 5000; ++k) low.push_back(0.99 * kCritical * (1.0 + ripple(k, 0.005)) / 1.005);
  EXPECT_TRUE(feed(below, low, {}).empty());

  // Up to a peak, down 3 % to a plateau whose ripple (0.5 %) is below h: one event, then none.
  GrainEventRule plateau({kCritical, 0.01});
  std::vector<double> loads;
  for (int k = 0; k < 100; ++k) loads.push_back(1.55 * kCritical * k / 100.0);
  for (int k = 0; k < 20000; ++k) loads.push_back(1.5 * kCritical * (1.0 + ripple(k, 0.005)));
  EXPECT_EQ(feed(plateau, loads, {}).size(), 1u);
  EXPECT_TRUE(plateau.spent());
}

TEST(GrainEventRule, UnloadedAndReloadedFiresAgain) {
  GrainEventRule rule({kCritical, 0.01});
  std::vector<double> loads;
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (int k = 0; k <= 1000; ++k) loads.push_back((1.5 + 0.2 * cycle) * kCritical * std::sin(std::numbers::pi * k / 1000));
  }
  const std::vector<Fired> events = feed(rule, loads, {});
  ASSERT_EQ(events.size(), 3u);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(events[c].event.force, (1.5 + 0.2 * c) * kCritical, 1e-4);
}

// A grain that leaves the surface while its load is near its peak fires that peak.
TEST(GrainEventRule, LeavingTheSurfaceFiresThePendingPeak) {
  GrainEventRule rule({kCritical, 0.5});
  const std::vector<Fired> events = feed(rule, {0.01, 0.04, 0.05, 0.045, 0.0}, {});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].step, 4);
  EXPECT_DOUBLE_EQ(events[0].event.force, 0.05);
}

// Dragged at a constant load 1.5 F_crit after a first peak, the grain chips once per fragment
// length of that load: every spacing is the span, to within one step's slide.
TEST(GrainEventRule, SlidingGrainChipsOncePerFragmentLength) {
  GrainEventRule rule({kCritical, 0.01});
  const double load = 1.5 * kCritical;
  const double step_slide = 0.01e-6;  // m per step
  std::vector<double> loads, xs;
  for (int k = 0; k < 100; ++k) loads.push_back(1.6 * kCritical * k / 100.0);
  for (int k = 0; k < 20000; ++k) loads.push_back(load * (1.0 + ripple(k, 0.003)));
  for (size_t k = 0; k < loads.size(); ++k) xs.push_back(static_cast<double>(k) * step_slide);
  const std::vector<Fired> events = feed(rule, loads, xs);
  ASSERT_GE(events.size(), 10u);
  EXPECT_FALSE(events[0].event.after_slide);
  for (size_t k = 2; k < events.size(); ++k) {
    EXPECT_TRUE(events[k].event.after_slide);
    const double spacing = events[k].event.point.x - events[k - 1].event.point.x;
    EXPECT_GE(spacing, span(events[k - 1].event.force));
    EXPECT_LE(spacing, span(events[k - 1].event.force) + step_slide * 1.0001);
    EXPECT_NEAR(spacing, span(load), 0.01 * span(load));
  }
}

// The memory is a plain value: restored into a fresh rule it goes on as the original.
TEST(GrainEventRule, MemoryRestoresTheRule) {
  GrainEventRule a({kCritical, 0.01});
  feed(a, {0.01, 0.04, 0.05, 0.045}, {});
  ASSERT_TRUE(a.spent());
  GrainEventRule b({kCritical, 0.01});
  b.restore(a.memory());
  const std::vector<double> rest = {0.046, 0.02, 0.05, 0.04};
  const std::vector<Fired> ea = feed(a, rest, {}), eb = feed(b, rest, {});
  ASSERT_EQ(ea.size(), eb.size());
  ASSERT_EQ(ea.size(), 1u);
  EXPECT_EQ(ea[0].step, eb[0].step);
  EXPECT_EQ(ea[0].event.force, eb[0].event.force);
}

TEST(GrainEventRule, RefusesBadParameters) {
  EXPECT_THROW(GrainEventRule({-1.0, 0.01}), std::invalid_argument);
  EXPECT_THROW(GrainEventRule({0.03, 1.0}), std::invalid_argument);
  try {
    GrainEventRule({0.03, -0.1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hysteresis = -0.1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kerf
