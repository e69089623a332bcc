// ns per call of the overlap kernel: an overlapping pair, a pair whose boxes overlap but
// whose polygons do not, and a pair rejected by its boxes alone; the first two cold (no
// memory of the pair), as the engine calls them (with the pair's SeparationMemory), and by the
// scalar path alone (no wide face test, as on a CPU without AVX-512). Inputs are drawn once
// (fixed seed) and cycled, so the branch predictor sees a realistic mix.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/face_lanes.h"

namespace kerf {
namespace {

// A random convex hexagon: six sorted random angles on a slightly noisy circle.
ConvexPolygon random_hexagon(std::mt19937_64& rng, Vec2 center, double radius) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    std::vector<double> angles(6);
    for (double& a : angles) a = 2 * std::numbers::pi * u(rng);
    std::sort(angles.begin(), angles.end());
    std::vector<Vec2> v;
    for (double a : angles) {
      const double r = radius * (0.85 + 0.3 * u(rng));
      v.push_back(center + Vec2{r * std::cos(a), r * std::sin(a)});
    }
    if (convex_polygon_defect(v).empty()) return ConvexPolygon::trusted(v);
  }
}

enum class PairKind { kOverlapping, kBoxesOnly, kBoxRejected };

std::vector<std::pair<PlacedPolygon, PlacedPolygon>> make_pairs(PairKind kind) {
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<PlacedPolygon, PlacedPolygon>> pairs;
  while (pairs.size() < 1024) {
    const ConvexPolygon a = random_hexagon(rng, {0, 0}, 1.0);
    const double angle = 2 * std::numbers::pi * u(rng);
    const double distance = kind == PairKind::kOverlapping ? 0.4 + 1.0 * u(rng)
                            : kind == PairKind::kBoxesOnly  ? 1.6 + 0.6 * u(rng)
                                                            : 3.0 + u(rng);
    const ConvexPolygon b = random_hexagon(
        rng, {distance * std::cos(angle), distance * std::sin(angle)}, 1.0);
    const PlacedPolygon pa = PlacedPolygon::from(a), pb = PlacedPolygon::from(b);
    const Overlap o = compute_overlap(pa, pb);
    const bool boxes = overlaps(pa.box, pb.box);
    const bool keep = kind == PairKind::kOverlapping ? o.overlapping()
                      : kind == PairKind::kBoxesOnly  ? boxes && !o.overlapping()
                                                      : !boxes;
    if (keep) pairs.emplace_back(pa, pb);
  }
  return pairs;
}

void run(benchmark::State& state, PairKind kind) {
  const auto pairs = make_pairs(kind);
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i];
    benchmark::DoNotOptimize(compute_overlap(a, b));
    i = (i + 1) & 1023;
  }
}

// The engine's call: each pair with its SeparationMemory, as a pair in the contact list
// keeps it from step to step. One untimed pass first fills the memories, as the step before
// does in a run (where bodies move by ~1e-6 of their size a step, so what was remembered
// nearly always still holds; here the pairs do not move at all).
void run_remembered(benchmark::State& state, PairKind kind) {
  const auto pairs = make_pairs(kind);
  std::vector<SeparationMemory> memories(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) compute_overlap(pairs[k].first, pairs[k].second, memories[k]);
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i];
    benchmark::DoNotOptimize(compute_overlap(a, b, memories[i]));
    i = (i + 1) & 1023;
  }
}

// The scalar path alone, as on a CPU without AVX-512: the wide face test's table emptied for the
// benchmark's length.
void run_scalar(benchmark::State& state, PairKind kind) {
  const ScalarPathOnly scalar;
  run(state, kind);
}

void BM_OverlapPair(benchmark::State& state) { run(state, PairKind::kOverlapping); }
void BM_RejectPair(benchmark::State& state) { run(state, PairKind::kBoxesOnly); }
void BM_RejectBox(benchmark::State& state) { run(state, PairKind::kBoxRejected); }
void BM_OverlapPairRemembered(benchmark::State& state) { run_remembered(state, PairKind::kOverlapping); }
void BM_RejectPairRemembered(benchmark::State& state) { run_remembered(state, PairKind::kBoxesOnly); }
void BM_OverlapPairScalar(benchmark::State& state) { run_scalar(state, PairKind::kOverlapping); }
void BM_RejectPairScalar(benchmark::State& state) { run_scalar(state, PairKind::kBoxesOnly); }

BENCHMARK(BM_OverlapPair);
BENCHMARK(BM_RejectPair);
BENCHMARK(BM_RejectBox);
BENCHMARK(BM_OverlapPairRemembered);
BENCHMARK(BM_RejectPairRemembered);
BENCHMARK(BM_OverlapPairScalar);
BENCHMARK(BM_RejectPairScalar);

}  // namespace
}  // namespace kerf
