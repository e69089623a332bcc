// The slurry as a module of the step loop: drag, Saffman lift and shear torque of the Couette
// flow between the surface (at rest) and the wire, on every free grain (docs/model.md section 3).
// The flow follows the wire: its height and speed are read each step from the wire body; the
// surface line is where the fluid rests (the mean top of the surface).
#pragma once

#include <vector>

#include "physics/fluid/couette.h"
#include "physics/fluid/fluid_forces.h"
#include "world/force_module.h"

namespace kerf {

class SlurryModule : public ForceModule {
 public:
  // `wire`: index of the wire body; `wire_bottom_offset`: from its centroid down to its
  // underside (m, > 0); `surface_line`: y of the fluid at rest (m).
  SlurryModule(SlurryProperties properties, FluidModel model, int wire, double wire_bottom_offset,
               double surface_line);

  std::string_view name() const override { return "slurry"; }
  double add_forces(const ModuleContext& context, std::span<double> force, double dt) override;

  void set_surface_line(double y) { surface_line_ = y; }
  double surface_line() const { return surface_line_; }

 private:
  SlurryProperties properties_;
  FluidModel model_;
  int wire_;
  double wire_bottom_offset_;
  double surface_line_;
  // The free bodies (the grains), found on the first call: a body's kind never changes, and
  // the step loop should not walk the surface's many fixed slots to find them.
  std::vector<int> free_bodies_;
  bool found_free_bodies_ = false;
};

}  // namespace kerf
