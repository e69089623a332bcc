// Feeds bytes to decode_checkpoint and, when they decode, restores them with World::restore
// into a real world of a small wire-saw scene (fuzz_world.h), then steps it a few times, as a
// resumed run would.
//
// A bug: a crash, undefined behaviour, a hang, or an exception escaping other than
// std::invalid_argument and SimulationError. Restore refuses with std::invalid_argument; a
// checkpoint within every bound may still hold a state the physics refuses once stepped (a
// grain at y = 1e300 has no height left in doubles: fluid_forces throws std::invalid_argument),
// which run_scene meets as a refused checkpoint and starts the run over, and the stability
// guard stops a run with SimulationError. And a refused checkpoint that changes the world:
// restore promises to leave it as it was.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>

#include "fuzz_world.h"
#include "world/checkpoint_codec.h"
#include "world/stability.h"

namespace {

// The world restored into, rebuilt only after a restore changed it (building it is the slow
// part), so that every input meets a world as make_fuzz_world() builds it.
std::unique_ptr<kerf::World>& world() {
  static std::unique_ptr<kerf::World> w = kerf::fuzz::make_fuzz_world();
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::unique_ptr<kerf::World>& w = world();
  const std::uint64_t before = w->state_digest();
  kerf::WorldCheckpoint checkpoint;
  try {
    checkpoint = kerf::decode_checkpoint(std::span<const std::uint8_t>(data, size));
    w->restore(checkpoint);
  } catch (const std::invalid_argument&) {
    if (w->state_digest() != before) __builtin_trap();  // refused, yet the world changed
    return 0;
  }
  try {
    for (int k = 0; k < 3; ++k) w->step();
  } catch (const kerf::SimulationError&) {
  } catch (const std::invalid_argument&) {
  }
  w = kerf::fuzz::make_fuzz_world();
  return 0;
}
