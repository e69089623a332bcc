// The default of every field a scene leaves out, and the check of every field against its
// allowed range: what each field's (param) option in scene.proto declares
// (declared_parameters.h), and, here, what depends on other fields.
#pragma once

#include "kerf/v1/scene.pb.h"

namespace kerf {

// The scene with every absent field set to its default: what a run records and hashes.
kerf::v1::Scene resolve_defaults(kerf::v1::Scene scene);

// Throws SceneError for the first field out of range, naming its path, value and range.
// Expects a resolved scene.
void validate_scene(const kerf::v1::Scene& resolved);

}  // namespace kerf
