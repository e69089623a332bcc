// The optional parts of a world's step loop, for the files that implement World.
#pragma once

#include <memory>
#include <vector>

#include "world/force_module.h"
#include "world/load_control.h"
#include "world/world.h"

namespace kerf {

struct World::Modules {
  std::unique_ptr<LoadControl> load_control;  // only when a body is load-controlled
  std::vector<std::unique_ptr<ForceModule>> physics;  // what the scene asked for
  std::vector<std::unique_ptr<StepObserver>> observers;
};

}  // namespace kerf
