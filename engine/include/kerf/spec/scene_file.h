// Reading a scene: JSON (protobuf's JSON mapping of kerf.v1.Scene), then `--set key=value`
// overrides by dotted path. Unknown keys are errors, never ignored.
#pragma once

#include <string>
#include <string_view>

#include "kerf/v1/scene.pb.h"

namespace kerf {

// Parses JSON text; `source` names it in messages. Throws SceneError.
kerf::v1::Scene parse_scene_json(std::string_view json, const std::string& source);
kerf::v1::Scene load_scene_file(const std::string& path);

// Applies "dotted.path=value" (for example "wire.speed_m_per_s=20"). Throws SceneError naming
// the key, and for an unknown key the keys that exist there.
void apply_override(kerf::v1::Scene& scene, std::string_view assignment);

}  // namespace kerf
