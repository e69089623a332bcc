#include "fuzz_world.h"

#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "scene/wire_saw_scene.h"
#include "spec/scene_to_world.h"

namespace kerf::fuzz {

namespace {

// Few grains, a short window and few piece slots: building the world takes milliseconds, its
// checkpoint is about 14 kB, the record of its run about 60 kB.
constexpr char kSceneJson[] = R"({
  "seed": 11,
  "window": {"length_um": 120},
  "grains": {"count": 4, "grit": "F500"},
  "wire": {"speed_m_per_s": 20, "pressure_pa": 2.0e5},
  "slurry": {"enabled": true},
  "fracture": {"enabled": true},
  "run": {"sim_time_s": 2e-7},
  "surface": {"piece_capacity": 40},
  "output": {"snapshot_interval_s": 1e-7}
})";

kerf::v1::Scene resolved_scene() {
  kerf::v1::Scene scene = resolve_defaults(parse_scene_json(kSceneJson, "fuzz_world.cpp"));
  validate_scene(scene);
  return scene;
}

}  // namespace

const kerf::v1::Scene& fuzz_scene() {
  static const kerf::v1::Scene scene = resolved_scene();
  return scene;
}

std::unique_ptr<World> make_fuzz_world() {
  WireSawScene built = build_wire_saw_scene(wire_saw_spec(fuzz_scene()));
  return std::make_unique<World>(std::move(built.bodies), built.options, std::move(built.modules),
                                 std::move(built.observers));
}

}  // namespace kerf::fuzz
