// From the scene message (resolved and validated) to the engine's wire-saw scene.
#pragma once

#include "kerf/v1/scene.pb.h"
#include "scene/wire_saw_scene.h"

namespace kerf {

WireSawSpec wire_saw_spec(const kerf::v1::Scene& resolved);

}  // namespace kerf
