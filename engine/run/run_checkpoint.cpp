#include "run/run_checkpoint.h"

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "world/checkpoint_codec.h"

namespace kerf {

namespace {

// The measures as the bytes hold them, checked before they are used: their counts index
// fixed arrays.
RunMeasures read_measures(std::span<const std::uint8_t> bytes) {
  RunMeasures m;
  std::memcpy(static_cast<void*>(&m), bytes.data(), sizeof m);
  if (const std::string defect = m.rate.state_defect(); !defect.empty()) {
    throw std::invalid_argument("checkpoint: measures.rate: " + defect);
  }
  const int phase = static_cast<int>(m.warmup.phase());
  if (phase < static_cast<int>(WarmupDetector::Phase::kPlaced) || phase > static_cast<int>(WarmupDetector::Phase::kDone)) {
    throw std::invalid_argument("checkpoint: measures.warmup.phase = " + std::to_string(phase) +
                                " is out of range; allowed [0, 3]");
  }
  return m;
}

}  // namespace

std::vector<std::uint8_t> encode_run_checkpoint(const World& world, const RunMeasures& measures) {
  static_assert(std::is_trivially_copyable_v<RunMeasures>);
  const std::vector<std::uint8_t> state = encode_checkpoint(world.checkpoint());
  const std::uint64_t world_size = state.size();
  // [size of the world's bytes][the world's bytes][the measures], by memcpy into one buffer.
  std::vector<std::uint8_t> out(sizeof world_size + state.size() + sizeof measures);
  std::memcpy(out.data(), &world_size, sizeof world_size);
  std::memcpy(out.data() + sizeof world_size, state.data(), state.size());
  std::memcpy(out.data() + sizeof world_size + state.size(), static_cast<const void*>(&measures), sizeof measures);
  return out;
}

void restore_run_checkpoint(std::span<const std::uint8_t> bytes, World& world, RunMeasures& measures) {
  std::uint64_t world_size = 0;
  if (bytes.size() < sizeof world_size + sizeof measures) {
    throw std::invalid_argument("checkpoint: " + std::to_string(bytes.size()) + " bytes are too few for a run checkpoint (at least " +
                                std::to_string(sizeof world_size + sizeof measures) + ")");
  }
  std::memcpy(&world_size, bytes.data(), sizeof world_size);
  // Compared without forming sizeof + world_size + sizeof, which a crafted size overflows.
  if (world_size != bytes.size() - sizeof world_size - sizeof measures) {
    throw std::invalid_argument("checkpoint: world_size = " + std::to_string(world_size) + " does not fit its " +
                                std::to_string(bytes.size()) + " bytes (the world's bytes and " +
                                std::to_string(sizeof measures) + " of measures): not written by this build of kerf");
  }
  const WorldCheckpoint state = decode_checkpoint(bytes.subspan(sizeof world_size, world_size));
  const RunMeasures restored = read_measures(bytes.subspan(sizeof world_size + world_size));
  world.restore(state);
  measures = restored;
}

}  // namespace kerf
