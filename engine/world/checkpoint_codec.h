// A world checkpoint as bytes, for a run record: written and read by the same build (the
// layout is this build's memory layout of plain values, behind a magic number and a version).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "world/world.h"

namespace kerf {

std::vector<uint8_t> encode_checkpoint(const WorldCheckpoint& c);
// Throws std::invalid_argument if the bytes are not a checkpoint of this format.
WorldCheckpoint decode_checkpoint(std::span<const uint8_t> bytes);

}  // namespace kerf
