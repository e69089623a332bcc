// A small, harsh kerf for the fracture tests: 12 F500 grains in a 200 um window under a fast,
// heavily loaded wire (50 m/s, 2.0e6 Pa), so that contact peaks pass F_crit within ~10 us.
#pragma once

#include <memory>

#include "scene/wire_saw_scene.h"

namespace kerf::testing {

inline WireSawSpec harsh_kerf_spec() {
  const Material& si = builtin_material("Si");
  WireSawSpec spec;
  spec.seed = 11;
  spec.window_length = 200e-6;
  spec.grain_count = 12;
  spec.grain_sizes = fit_lognormal(require_grit("F500").sizes);
  spec.grain_material = &builtin_material("SiC");
  spec.wire_material = &builtin_material("steel");
  spec.surface_material = &si;
  spec.wire_speed = 50.0;
  spec.pressure = 2e6;
  spec.surface_capacity = 400;
  spec.fracture_settings.indentation = indentation_parameters_for(si);
  spec.fracture_settings.events = event_rule_parameters_for(spec.fracture_settings.indentation);
  return spec;
}

// The world of a built scene, and where its fracture module is (owned by the world).
struct BuiltKerf {
  WireSawScene scene;
  FractureModule* fracture = nullptr;
  std::unique_ptr<World> world;
};

inline BuiltKerf build_kerf(const WireSawSpec& spec) {
  BuiltKerf k;
  k.scene = build_wire_saw_scene(spec);
  k.fracture = k.scene.fracture;
  k.world = std::make_unique<World>(k.scene.bodies, k.scene.options, std::move(k.scene.modules),
                                    std::move(k.scene.observers));
  return k;
}

}  // namespace kerf::testing
