// A physics module of the step loop: something that adds forces to bodies every step (the
// slurry now; others later). A scene that does not use a module does not create it, so it
// costs nothing; one that does pays only for its own loop.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "world/body.h"

namespace kerf {

// What a module may read of the world at the point where forces are evaluated.
struct ModuleContext {
  int bodies = 0;
  std::span<const double> q;  // [x..., y..., phi...]
  std::span<const double> v;
  const std::vector<BodySpec>* specs = nullptr;
  // Each body's shape turned by its angle (about its centroid): its bounding box.
  const std::vector<Aabb>* rotated_boxes = nullptr;
  double time = 0.0;

  Vec2 position(int i) const { return {q[i], q[bodies + i]}; }
  Vec2 velocity(int i) const { return {v[i], v[bodies + i]}; }
  double angular_velocity(int i) const { return v[2 * bodies + i]; }
};

class ForceModule {
 public:
  virtual ~ForceModule() = default;
  virtual std::string_view name() const = 0;
  // Adds forces and torques to `force` ([fx..., fy..., torque...]) and returns the work they
  // do on the bodies over the step dt, for the energy ledger.
  virtual double add_forces(const ModuleContext& context, std::span<double> force, double dt) = 0;
};

class World;

// Something that acts between steps and may change the world's fixed bodies (fracture, which
// cuts the surface). Runs after every step, in the order given.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual std::string_view name() const = 0;
  virtual void after_step(World& world) = 0;
  // What it remembers between steps, as numbers, for checkpoints (none by default).
  virtual std::vector<double> save_state() const { return {}; }
  // Throws std::invalid_argument naming the entry when `state` is not one this observer could
  // have saved in a world like `world` (built from the same scene), and changes nothing: a
  // checkpoint may come from anywhere, and is checked whole before any of it is restored.
  virtual void check_state(std::span<const double> state, const World& /*world*/) const {
    if (!state.empty()) {
      throw std::invalid_argument("checkpoint: the state of observer '" + std::string(name()) + "' has " +
                                  std::to_string(state.size()) + " values; it keeps none");
    }
  }
  // check_state, then the state restored.
  virtual void restore_state(std::span<const double> state, const World& world) { check_state(state, world); }
};

}  // namespace kerf
