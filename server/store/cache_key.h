// The result cache's key (docs/service.md, "The cache"): SHA-256, as 64 lowercase hex
// digits, of the model version and the canonical physics-only encoding of the resolved scene.
// Fields that do not change the physics (output cadence, labels, priority, snapshot cadence
// of a watch) are not in it.
#pragma once

#include <string>
#include <string_view>

#include "kerf/v1/scene.pb.h"

namespace kerf::store {

// `resolved` must have every default filled in (spec/scene_defaults.h).
std::string cache_key(const kerf::v1::Scene& resolved, std::string_view model_version);

}  // namespace kerf::store
