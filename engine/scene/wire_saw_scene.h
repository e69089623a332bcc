// The wire-sawing scene of docs/model.md section 1, built from its parameters: a row of static
// silicon blocks along the bottom of a window periodic in x, grains (Voronoi cells scaled to
// sizes drawn from the grit's lognormal) placed without overlap above it, and the wire on top:
// a load-controlled steel strip pressed down by p0 L D and dragged along x at v_wire.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "physics/fluid/couette.h"
#include "physics/fluid/fluid_forces.h"
#include "physics/fracture/fracture_module.h"
#include "scene/grit.h"
#include "scene/size_sampler.h"
#include "world/world.h"

namespace kerf {

struct WireSawSpec {
  uint64_t seed = 1;
  double window_length = 500e-6;  // L, m
  int grain_count = 40;
  LognormalSize grain_sizes;      // ln(d / 1 um) ~ N(mu, sigma^2)
  SizeRange grain_size_range;     // drawn within it (default: the whole distribution)
  int lloyd_iterations = 2;
  const Material* grain_material = nullptr;
  double wire_speed = 10.0;       // m/s
  double pressure = 1e5;          // Pa
  double slice_depth = 0.0;       // D, m; 0: the median grain size exp(mu) um (docs/model.md)
  double wire_thickness = 120e-6; // m: the wire's y-inertia is a steel strip L x D x this
  const Material* wire_material = nullptr;
  double block_length = 25e-6;    // m, surface blocks
  double block_height = 25e-6;
  const Material* surface_material = nullptr;
  bool slurry = true;
  SlurryProperties slurry_properties;
  FluidModel fluid_model;         // the choices docs/model.md leaves open (fluid_forces.h)
  bool fracture = true;
  FractureSettings fracture_settings;
  // Slots for surface pieces: fracture cuts blocks into more pieces than there were.
  int surface_capacity = 4096;
  WorldOptions world;             // contact rules, integrator, time step (window is set here)
};

struct WireSawScene {
  std::vector<BodySpec> bodies;
  WorldOptions options;
  std::vector<std::unique_ptr<ForceModule>> modules;
  std::vector<std::unique_ptr<StepObserver>> observers;
  FractureModule* fracture = nullptr;  // owned by observers (then by the world), or none
  int wire = 0;
  int first_surface = 0, surface_count = 0;  // slots; the first `surface_blocks` active
  int surface_blocks = 0;
  double block_height = 0.0;
  int first_grain = 0, grain_count = 0;
  double slice_depth = 0.0;     // D in use, m
  double load = 0.0;            // p0 L D, N
  double surface_top = 0.0;     // y of the surface's top at t = 0, m
};

WireSawScene build_wire_saw_scene(const WireSawSpec& spec);

}  // namespace kerf
