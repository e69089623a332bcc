// A run resumed from a checkpoint is bit-identical to the run that never stopped.
#include <gtest/gtest.h>

#include "cases/shear_cell.h"
#include "harsh_kerf.h"
#include "world/checkpoint_codec.h"

namespace kerf {
namespace {

// Runs `first` steps, checkpoints, runs `then` more; restores the checkpoint into a fresh
// world and runs `then` again. Both digests must agree.
template <class Make>
void expect_bit_identical_resume(Make make, long long first, long long then) {
  std::unique_ptr<World> a = make();
  for (long long k = 0; k < first; ++k) a->step();
  const WorldCheckpoint c = a->checkpoint();
  for (long long k = 0; k < then; ++k) a->step();

  std::unique_ptr<World> b = make();
  b->restore(c);
  EXPECT_EQ(b->time(), c.time);
  for (long long k = 0; k < then; ++k) b->step();
  EXPECT_EQ(a->state_digest(), b->state_digest());
  EXPECT_EQ(a->energy().residual(), b->energy().residual());
}

TEST(Checkpoint, ShearCellResumesBitIdenticallyWithEitherIntegrator) {
  for (IntegratorKind kind : {IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet}) {
    ShearCellSpec spec;
    spec.grains = 20;
    spec.integrator = kind;
    const ShearCell cell = make_shear_cell(spec);
    expect_bit_identical_resume([&] { return std::make_unique<World>(cell.bodies, cell.options); }, 1500, 1500);
  }
}

TEST(Checkpoint, FracturingKerfResumesWithItsSurfaceAndEventRules) {
  const WireSawSpec spec = testing::harsh_kerf_spec();
  const FractureModule* fracture = nullptr;
  auto make = [&] {
    WireSawScene scene = build_wire_saw_scene(spec);
    fracture = scene.fracture;
    return std::make_unique<World>(scene.bodies, scene.options, std::move(scene.modules), std::move(scene.observers));
  };
  // Find a moment after the first removals, then resume from there across more of them.
  std::unique_ptr<World> probe = make();
  while (fracture->events().size() < 3 && probe->time() < 2e-5) probe->step();
  ASSERT_GE(fracture->events().size(), 3u) << "the harsh kerf should fracture within 20 us";
  const long long first = probe->steps();
  probe.reset();
  expect_bit_identical_resume(make, first, 20000);

  // And the fracture log and episodes come back too: the same removals follow.
  std::unique_ptr<World> a = make();
  const FractureModule* fa = fracture;
  for (long long k = 0; k < first; ++k) a->step();
  const WorldCheckpoint c = a->checkpoint();
  for (long long k = 0; k < 20000; ++k) a->step();
  std::unique_ptr<World> b = make();
  const FractureModule* fb = fracture;
  b->restore(c);
  for (long long k = 0; k < 20000; ++k) b->step();
  ASSERT_EQ(fa->events().size(), fb->events().size());
  EXPECT_EQ(fa->removed_area(), fb->removed_area());
  for (size_t k = 0; k < fa->events().size(); ++k) EXPECT_EQ(fa->events()[k].time, fb->events()[k].time);
}

TEST(CheckpointCodec, BytesRoundTripToTheSameResumedState) {
  ShearCellSpec spec;
  spec.grains = 20;
  const ShearCell cell = make_shear_cell(spec);
  World a(cell.bodies, cell.options);
  for (int k = 0; k < 1000; ++k) a.step();
  const std::vector<uint8_t> bytes = encode_checkpoint(a.checkpoint());
  for (int k = 0; k < 1000; ++k) a.step();
  World b(cell.bodies, cell.options);
  b.restore(decode_checkpoint(bytes));
  for (int k = 0; k < 1000; ++k) b.step();
  EXPECT_EQ(a.state_digest(), b.state_digest());
}

TEST(CheckpointCodec, RefusesWhatIsNotACheckpoint) {
  const std::vector<uint8_t> junk(64, 7);
  EXPECT_THROW(decode_checkpoint(junk), std::invalid_argument);
  ShearCellSpec spec;
  spec.grains = 16;
  const ShearCell cell = make_shear_cell(spec);
  World w(cell.bodies, cell.options);
  std::vector<uint8_t> truncated = encode_checkpoint(w.checkpoint());
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(decode_checkpoint(truncated), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
