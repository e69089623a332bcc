// The dense packing of equal squares (three contacts per square at every size), single
// thread: body-steps per second at the sizes tests/bench/peer_lammps.sh runs LAMMPS at, and
// at 64 and 4096 for the cost per body-step that must not grow with N.
#include <benchmark/benchmark.h>

#include "cases/dense_squares.h"

namespace kerf {
namespace {

void BM_DenseSquares(benchmark::State& state) {
  DenseSquaresSpec spec;
  spec.squares = static_cast<int>(state.range(0));
  const DenseSquares packing = make_dense_squares(spec);
  World world(packing.bodies, packing.options);
  // The same simulated time before timing at every size: the timed steps see a settled stack.
  for (int k = 0; k < 1000; ++k) world.step();
  for (auto _ : state) world.step();
  const double steps = static_cast<double>(state.iterations());
  state.counters["body_steps_per_second"] =
      benchmark::Counter(steps * spec.squares, benchmark::Counter::kIsRate);
  state.counters["ns_per_body_step"] = benchmark::Counter(
      steps * spec.squares, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_body"] = static_cast<double>(world.contacts().size()) / spec.squares;
}
BENCHMARK(BM_DenseSquares)->Arg(32)->Arg(64)->Arg(128)->Arg(512)->Arg(4096)->Unit(benchmark::kMicrosecond);

// The same stack on 1 and 2 threads of the step (numerics.threads), at 400 and 4000 squares:
// the speed-up is the ratio of the two rows' body-steps per second (the results are the same
// to the bit, tests/unit/world/step_threads_test.cpp). Real time, not the main thread's CPU.
void BM_DenseSquaresThreads(benchmark::State& state) {
  DenseSquaresSpec spec;
  spec.squares = static_cast<int>(state.range(0));
  DenseSquares packing = make_dense_squares(spec);
  packing.options.threads = static_cast<int>(state.range(1));
  World world(packing.bodies, packing.options);
  for (int k = 0; k < 1000; ++k) world.step();
  for (auto _ : state) world.step();
  state.counters["body_steps_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * spec.squares, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DenseSquaresThreads)
    ->ArgsProduct({{400, 4000}, {1, 2}})
    ->ArgNames({"squares", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kerf
