// What each parameter's own (param) option says, applied to a scene by walking the descriptors:
// its default, and its range or table of names. What depends on other fields is
// scene_defaults.cpp's.
#pragma once

#include "kerf/v1/scene.pb.h"

namespace kerf {

// Sets every absent parameter that declares a default (a number, a flag, a text, or a choice's
// value 0) to it. Leaves alone those whose default is a rule.
void fill_declared_defaults(kerf::v1::Scene& scene);

// Throws SceneError for the first set parameter outside its declared range, or, for a text of
// the material table, not in it.
void check_declared_limits(const kerf::v1::Scene& scene);

}  // namespace kerf
