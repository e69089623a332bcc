// The version of the physics model. The result cache keys every result by the scene and this
// version, so it must be bumped whenever a change to the engine changes results (a force law,
// a default, the integrator, the random streams): old results then stay in the database,
// queryable by their version, but are never served for the new model.
#pragma once

namespace kerf {

inline constexpr const char* kModelVersion = "kerf-model-1";

}  // namespace kerf
