// The version of the physics model. The result cache keys every result by the scene and this
// version, so it must be bumped whenever a change to the engine changes results (a force law,
// a default, the integrator, the random streams): old results then stay in the database,
// queryable by their version, but are never served for the new model.
//   kerf-model-1: the first engine (overlaps by a Sutherland-Hodgman clip).
//   kerf-model-2: the overlap clip of convex_clip.h (overlap polygons agree with model 1's
//                 Sutherland-Hodgman clip to ~1e-13 relative, so trajectories part after a
//                 while and statistics agree).
//   kerf-model-3: a removal rate the numerics do not decide (docs/model.md section 10): the
//                 plastic grain-silicon law, damping sized on the contact's own stiffness,
//                 the grain's event rule on its elastic load, truncated grain sizes, rates
//                 measured after the warm-up.
#pragma once

namespace kerf {

inline constexpr const char* kModelVersion = "kerf-model-3";

}  // namespace kerf
