#include "physics/fluid/slurry_module.h"

namespace kerf {

SlurryModule::SlurryModule(SlurryProperties properties, FluidModel model, int wire,
                           double wire_bottom_offset, double surface_line)
    : properties_(properties),
      model_(model),
      wire_(wire),
      wire_bottom_offset_(wire_bottom_offset),
      surface_line_(surface_line) {
  validate_slurry_properties(properties_);
}

double SlurryModule::add_forces(const ModuleContext& c, std::span<double> force, double dt) {
  const int n = c.bodies;
  CouetteFlow flow;
  flow.y_surface = surface_line_;
  flow.y_wire = c.position(wire_).y - wire_bottom_offset_;
  flow.wire_speed = c.velocity(wire_).x;
  if (!(flow.gap() > 0.0)) return 0.0;  // the wire on the surface: no fluid layer left
  double work = 0.0;
  const FlowFactors factors = flow_factors(flow, properties_);
  const std::vector<BodySpec>& specs = *c.specs;
  if (!found_free_bodies_) {
    for (int i = 0; i < n; ++i) {
      if (specs[i].kind == BodyKind::kFree) free_bodies_.push_back(i);
    }
    found_free_bodies_ = true;
  }
  for (const int i : free_bodies_) {
    const Vec2 centre = c.position(i);
    // The grain's height range in the world frame, from its turned shape's box: rounding is
    // monotonic, so min_k (y_k + y_c) is min_k y_k + y_c to the bit.
    const Aabb& box = (*c.rotated_boxes)[i];
    const Vec2 velocity = c.velocity(i);
    const double spin = c.angular_velocity(i);
    const FluidLoad load = fluid_forces(box.lo.y + centre.y, box.hi.y + centre.y, centre, velocity, spin,
                                        specs[i].depth, flow, properties_, model_, factors);
    force[i] += load.drag_x;
    force[n + i] += load.lift_y;
    force[2 * n + i] += load.torque;
    work += fluid_power(load, velocity, spin) * dt;
  }
  return work;
}

}  // namespace kerf
