// The version of the physics model. The result cache keys every result by the scene and this
// version, so it must be bumped whenever a change to the engine changes results (a force law,
// a default, the integrator, the random streams): old results then stay in the database,
// queryable by their version, but are never served for the new model.
//   kerf-model-1: sessions 1-3.
//   kerf-model-2: the overlap clip of convex_clip.h (overlap polygons agree with model 1's
//                 Sutherland-Hodgman clip to ~1e-13 relative, so trajectories part after a
//                 while and statistics agree).
#pragma once

namespace kerf {

inline constexpr const char* kModelVersion = "kerf-model-2";

}  // namespace kerf
