// The reference scene of the paper (engine/scenes/reference.json, built the way kerf-sim run
// builds it), single thread: steps per second, simulated microseconds per wall second, and
// each part's share of the step from a second, profiled run.
#include <benchmark/benchmark.h>

#include <string>

#include "measure/removal_rate.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "spec/scene_to_world.h"

namespace kerf {
namespace {

World make_reference(bool profile) {
  const kerf::v1::Scene scene = resolve_defaults(load_scene_file(std::string(KERF_SCENES_DIR) + "/reference.json"));
  WireSawSpec spec = wire_saw_spec(scene);
  spec.world.profile = profile;
  WireSawScene built = build_wire_saw_scene(spec);
  return World(std::move(built.bodies), built.options, std::move(built.modules), std::move(built.observers));
}

void BM_ReferenceScene(benchmark::State& state) {
  // The timed run: settled for 100k steps (the wire is on the grains, the slurry has them
  // moving), then steps with the measurement kerf-sim run adds (a rate sample every 16).
  World world = make_reference(false);
  for (int k = 0; k < 100000; ++k) world.step();
  RemovalRateEstimator rate;
  for (auto _ : state) {
    world.step();
    if (world.steps() % 16 == 0) rate.add(world.time(), 0.0);
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_second"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["sim_us_per_wall_second"] = benchmark::Counter(steps * world.dt() * 1e6, benchmark::Counter::kIsRate);
  // How much BM_RejectPair (the kernel's cold path) counts in a run; the rest is remembered.
  state.counters["cold_share_of_apart"] = world.pair_outcomes().cold_share_of_apart();

  // The shares, from a profiled copy over the same stretch.
  World profiled = make_reference(true);
  for (int k = 0; k < 100000 + 20000; ++k) profiled.step();
  const StepProfile& p = profiled.profile();
  double total = p.integrate + p.pair_list + p.contacts + p.other_forces;
  for (const auto& m : p.modules) total += m.second;
  for (const auto& o : p.observers) total += o.second;
  state.counters["share_contacts"] = p.contacts / total;
  state.counters["share_integrate"] = p.integrate / total;
  state.counters["share_pair_list"] = p.pair_list / total;
  state.counters["share_other"] = p.other_forces / total;
  for (const auto& m : p.modules) state.counters["share_" + m.first] = m.second / total;
  for (const auto& o : p.observers) state.counters["share_" + o.first] = o.second / total;
}
BENCHMARK(BM_ReferenceScene)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace
}  // namespace kerf
