// Feeds bytes to restore_run_checkpoint (run/run_checkpoint.h): a run record's /checkpoint as
// run_scene reads it on a resume, the world's checkpoint and the run's measures, restored into
// a real world of a small wire-saw scene (fuzz_world.h).
//
// A bug: a crash, undefined behaviour, a hang, or an exception other than std::invalid_argument
// escaping; and a refused checkpoint that changes the world.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>

#include "fuzz_world.h"
#include "run/run_checkpoint.h"

namespace {

std::unique_ptr<kerf::World>& world() {
  static std::unique_ptr<kerf::World> w = kerf::fuzz::make_fuzz_world();
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::unique_ptr<kerf::World>& w = world();
  const std::uint64_t before = w->state_digest();
  kerf::RunMeasures measures;
  try {
    kerf::restore_run_checkpoint(std::span<const std::uint8_t>(data, size), *w, measures);
  } catch (const std::invalid_argument&) {
    if (w->state_digest() != before) __builtin_trap();
    return 0;
  }
  // The measures are used as a run goes on: a report of them must hold.
  (void)measures.rate.batch_means();
  w = kerf::fuzz::make_fuzz_world();
  return 0;
}
