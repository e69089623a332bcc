// What a run record keeps to resume a run: the world's checkpoint and the run's measures (the
// removal-rate estimator and the warm-up detector), so that the resumed run's rate equals the
// uninterrupted run's.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "measure/removal_rate.h"
#include "measure/warmup.h"
#include "world/world.h"

namespace kerf {

// What a run measures as it goes, beside the world (plain values: checkpointed as bytes).
struct RunMeasures {
  RemovalRateEstimator rate;  // fed from the end of the warm-up on
  WarmupDetector warmup;
};

std::vector<std::uint8_t> encode_run_checkpoint(const World& world, const RunMeasures& measures);
// Throws std::invalid_argument when the bytes were not written by this build.
void restore_run_checkpoint(std::span<const std::uint8_t> bytes, World& world, RunMeasures& measures);

}  // namespace kerf
