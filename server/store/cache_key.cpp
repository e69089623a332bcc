#include "store/cache_key.h"

#include "kerf/spec/canonical_json.h"
#include "store/sha256.h"

namespace kerf::store {

std::string cache_key(const kerf::v1::Scene& resolved, std::string_view model_version) {
  // The version comes first and ends at the newline: no version is a prefix of the JSON
  // (which starts with '{'), so two (version, scene) pairs never share their text.
  const std::string physics = kerf::canonical_json(resolved, kerf::CanonicalPart::kPhysicsOnly);
  std::string text;
  text.reserve(model_version.size() + 1 + physics.size());
  text.append(model_version);
  text.push_back('\n');
  text.append(physics);
  return sha256_hex(text);
}

}  // namespace kerf::store
