// Fracture in a running wire-saw scene: removals keep the books and the surface valid, and a
// grain in contact when material goes does not explode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "harsh_kerf.h"

namespace kerf {
namespace {

struct HarshKerf {
  testing::BuiltKerf built = testing::build_kerf(testing::harsh_kerf_spec());
  WireSawScene& scene = built.scene;
  World* world = built.world.get();

  double surface_area() const {
    double a = 0.0;
    for (int s = scene.first_surface; s < scene.first_surface + scene.surface_count; ++s) {
      if (world->active(s)) a += world->area(s);
    }
    return a;
  }
};

TEST(FractureRun, RemovedAreaIsWhatTheSurfaceLostAndThePiecesStayValid) {
  HarshKerf k;
  const double initial = k.surface_area();
  size_t seen = 0;
  double logged = 0.0;
  while (k.world->time() < 2e-5 && k.built.fracture->events().size() < 40) {
    // The harsh kerf (50 m/s, 20 times the paper's pressure) may reach the overlap guard; the
    // events before it are what is checked.
    try {
      k.world->step();
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.quantity(), "overlap") << e.what();
      break;
    }
    const auto& events = k.built.fracture->events();
    for (; seen < events.size(); ++seen) {
      logged += events[seen].removed_area;
      // Every event: the log and the surface agree to 1e-9 of what has been removed.
      ASSERT_NEAR(initial - k.surface_area(), logged, 1e-9 * logged) << "event " << seen;
      EXPECT_GT(events[seen].normal_force, 0.03);  // only peaks above F_crit remove
      EXPECT_GT(events[seen].median_depth, 0.0);
    }
  }
  ASSERT_GE(seen, 5u) << "the harsh kerf should fracture within 20 us";
  for (int s = k.scene.first_surface; s < k.scene.first_surface + k.scene.surface_count; ++s) {
    if (!k.world->active(s)) continue;
    EXPECT_EQ(convex_polygon_defect(k.world->polygon(s).vertices()), "") << "piece " << s;
  }
}

TEST(FractureRun, AGrainInContactWhenMaterialGoesDoesNotExplode) {
  HarshKerf k;
  const double wire_speed = 50.0;
  size_t seen = 0;
  while (k.world->time() < 2e-5 && seen < 20) {
    k.world->step();
    seen = k.built.fracture->events().size();
    // No grain ever moves much faster than the wire drives it, and energy stays accounted for.
    for (int g = k.scene.first_grain; g < k.scene.first_grain + k.scene.grain_count; ++g) {
      ASSERT_LT(norm(k.world->velocity(g)), 10 * wire_speed) << "grain " << g << " at t = " << k.world->time();
    }
  }
  ASSERT_GE(seen, 5u);
  EXPECT_LT(std::abs(k.world->energy().relative_residual()), 1e-2);
}

// The largest elastic part of any grain-surface contact force each grain has felt so far,
// and how many events came with a peak above it (which only the dashpot can add).
struct EventForces {
  size_t events = 0;
  size_t above_elastic = 0;
  bool all_above_critical = true;
  bool stopped = false;  // by the overlap guard, before 30 events or 40 us
};

EventForces run_with(EventForce event_force) {
  WireSawSpec spec = testing::harsh_kerf_spec();
  spec.fracture_settings.event_force = event_force;
  testing::BuiltKerf k = testing::build_kerf(spec);
  std::map<int, double> max_elastic;
  EventForces r;
  while (k.world->time() < 4e-5 && k.fracture->events().size() < 30) {
    // This kerf is harsh enough that about half of its seeds reach the overlap guard within
    // 40 us (with either clip: 10 and 9 of 20 seeds). A guard stop ends the run; the events
    // before it are what the rule is judged on.
    try {
      k.world->step();
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.quantity(), "overlap") << e.what();
      r.stopped = true;
      break;
    }
    // Before the events of this step are read: the loads the rule saw this step, each grain's
    // elastic forces on the surface pieces it touches, summed.
    std::map<int, double> load;
    k.world->for_each_contact([&](int i, int j, double, double elastic, Vec2, Vec2) {
      if (i >= k.scene.first_surface && i < k.scene.first_surface + k.scene.surface_count) {
        load[j] += std::max(0.0, elastic);
      }
    });
    for (const auto& [grain, l] : load) max_elastic[grain] = std::max(max_elastic[grain], l);
    const auto& events = k.fracture->events();
    for (; r.events < events.size(); ++r.events) {
      const RemovalEvent& e = events[r.events];
      r.above_elastic += e.normal_force > max_elastic[e.grain];
      r.all_above_critical &= e.normal_force > 0.03;
    }
  }
  return r;
}

TEST(FractureRun, TheElasticEventForceLeavesTheDashpotOut) {
  // "elastic" (the default): every event's force is one of the elastic loads the grain put on
  // the surface; "total" also fires on peaks that the damping lifts above them, in this harsh
  // kerf.
  // Each run stops at 30 events, 40 us or the overlap guard.
  const EventForces elastic = run_with(EventForce::kElastic);
  const EventForces total = run_with(EventForce::kTotal);
  ASSERT_GE(elastic.events, 5u);
  ASSERT_GE(total.events, 5u);
  EXPECT_EQ(elastic.above_elastic, 0u);
  EXPECT_GT(total.above_elastic, 0u);  // here: all 30 of 30 (and 6 with "elastic", guard-stopped at 38 us)
  EXPECT_TRUE(elastic.all_above_critical && total.all_above_critical);
}

}  // namespace
}  // namespace kerf
