#include "run/run_checkpoint.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "world/checkpoint_codec.h"

namespace kerf {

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
  if (bytes.size() < sizeof world_size) throw std::invalid_argument("checkpoint: truncated");
  std::memcpy(&world_size, bytes.data(), sizeof world_size);
  if (bytes.size() != sizeof world_size + world_size + sizeof measures) {
    throw std::invalid_argument("checkpoint: not written by this build of kerf");
  }
  world.restore(decode_checkpoint(bytes.subspan(sizeof world_size, world_size)));
  std::memcpy(static_cast<void*>(&measures), bytes.data() + sizeof world_size + world_size, sizeof measures);
}

}  // namespace kerf
