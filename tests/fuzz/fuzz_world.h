// The world the checkpoint fuzzers restore into, and the scene it is built from: a small
// wire-saw scene with fracture and the slurry on, so that a checkpoint carries every kind of
// state a real run's does (the fracture module's and the slurry's observers among them). The
// seed writer (make_seeds.cpp) takes its checkpoints from a run of the same scene, so that
// the seeds fit this world.
#pragma once

#include <memory>

#include "kerf/v1/scene.pb.h"
#include "world/world.h"

namespace kerf::fuzz {

// The scene, resolved and validated: what run_scene would run.
const kerf::v1::Scene& fuzz_scene();

// A fresh world of fuzz_scene(), as run_scene builds it before a restore.
std::unique_ptr<World> make_fuzz_world();

}  // namespace kerf::fuzz
