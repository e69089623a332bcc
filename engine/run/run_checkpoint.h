// What a run record keeps to resume a run: the world's checkpoint and the removal-rate
// estimator, so that the resumed run's rate equals the uninterrupted run's.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "measure/removal_rate.h"
#include "world/world.h"

namespace kerf {

std::vector<std::uint8_t> encode_run_checkpoint(const World& world, const RemovalRateEstimator& rate);
// Throws std::invalid_argument when the bytes were not written by this build.
void restore_run_checkpoint(std::span<const std::uint8_t> bytes, World& world, RemovalRateEstimator& rate);

}  // namespace kerf
