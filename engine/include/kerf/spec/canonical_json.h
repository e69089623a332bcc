// The canonical text of a resolved scene: keys sorted, one spelling per number (the shortest
// that reads back exactly: 10, 10.0 and 1e1 all print "10"; -0 prints "0"), no spaces. Two
// scenes with the same physics give the same text, whatever their files looked like: it is
// what runs record and what the result cache hashes.
#pragma once

#include <string>

#include "kerf/v1/scene.pb.h"

namespace kerf {

enum class CanonicalPart {
  kEverything,   // the whole scene (what a run records)
  kPhysicsOnly,  // without what does not change the result (output cadence, threads): the cache key
};

std::string canonical_json(const kerf::v1::Scene& resolved, CanonicalPart part = CanonicalPart::kEverything);

}  // namespace kerf
