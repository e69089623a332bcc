// The dense periodic shear cell at 40, 400 and 4000 grains, single thread: steps per second
// and grain-steps per second, the cost per grain-step that must not grow with N. Then the
// same 400 grains without each optional module, to show an absent module costs nothing.
#include <benchmark/benchmark.h>

#include "cases/shear_cell.h"

namespace kerf {
namespace {

// Runs the cell for the same simulated time first at every size, so that the timed steps
// see the same state of the packing (contacts per grain is reported to show it).
void run_cell(benchmark::State& state, ShearCellSpec spec) {
  const ShearCell cell = make_shear_cell(spec);
  World world(cell.bodies, cell.options);
  for (int k = 0; k < 2000; ++k) world.step();
  for (auto _ : state) world.step();
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_second"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["grain_steps_per_second"] =
      benchmark::Counter(steps * spec.grains, benchmark::Counter::kIsRate);
  state.counters["contacts_per_grain"] =
      static_cast<double>(world.contacts().size()) / spec.grains;
  // How much BM_RejectPair (the kernel's cold path) counts in a run; the rest is remembered.
  state.counters["cold_share_of_apart"] = world.pair_outcomes().cold_share_of_apart();
}

void BM_ShearCell(benchmark::State& state) {
  ShearCellSpec spec;
  spec.grains = static_cast<int>(state.range(0));
  run_cell(state, spec);
}
BENCHMARK(BM_ShearCell)->Arg(40)->Arg(400)->Arg(4000)->Unit(benchmark::kMicrosecond);

// 400 grains with every module of this cell, without load control, and without periodicity.
void BM_ShearCellModules(benchmark::State& state) {
  ShearCellSpec spec;
  spec.grains = 400;
  spec.load_controlled = state.range(0) != 1;
  spec.periodic = state.range(0) != 2;
  state.SetLabel(state.range(0) == 0 ? "periodic + load control"
                 : state.range(0) == 1 ? "periodic, no load control"
                                       : "load control, not periodic");
  run_cell(state, spec);
}
BENCHMARK(BM_ShearCellModules)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The stability guard's cost: the 400-grain cell with the guard on (as every run) and off.
void BM_ShearCellGuard(benchmark::State& state) {
  ShearCellSpec spec;
  spec.grains = 400;
  ShearCell cell = make_shear_cell(spec);
  cell.options.stability.enabled = state.range(0) != 0;
  state.SetLabel(state.range(0) != 0 ? "guard on" : "guard off");
  World world(cell.bodies, cell.options);
  for (int k = 0; k < 2000; ++k) world.step();
  for (auto _ : state) world.step();
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ShearCellGuard)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kerf
