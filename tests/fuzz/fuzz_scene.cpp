// Feeds a scene file and `--set` overrides through what a run does with them before it starts:
// parse_scene_json, apply_override for each override, resolve_defaults and validate_scene (as
// kerf-sim run and the server's job manager do), then, for a scene that passes, its canonical
// text (the record's and the cache key's) and the engine's wire-saw spec.
//
// Input: the scene's JSON, then, after a line "--set", one override "dotted.path=value" a line.
//
// A bug: a crash, undefined behaviour, a hang, or an exception escaping that is not the
// engine's documented SceneError / std::invalid_argument. And, for a valid scene, canonical
// text that does not read back to itself: the cache key would then depend on how a scene was
// spelt, not only on its physics.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "kerf/spec/canonical_json.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"
#include "spec/scene_to_world.h"

namespace {

struct SplitInput {
  std::string_view json;
  std::vector<std::string_view> overrides;
};

SplitInput split(std::string_view text) {
  constexpr std::string_view kMarker = "\n--set\n";
  SplitInput out;
  const std::size_t at = text.find(kMarker);
  out.json = text.substr(0, at);
  if (at == std::string_view::npos) return out;
  std::string_view rest = text.substr(at + kMarker.size());
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    out.overrides.push_back(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const SplitInput input = split(std::string_view(reinterpret_cast<const char*>(data), size));
  kerf::v1::Scene scene;
  try {
    kerf::v1::Scene given = kerf::parse_scene_json(input.json, "fuzz");
    for (const std::string_view assignment : input.overrides) kerf::apply_override(given, assignment);
    scene = kerf::resolve_defaults(given);
    kerf::validate_scene(scene);
  } catch (const std::invalid_argument&) {
    return 0;  // SceneError is one: the scene is refused, as it should be
  }
  // A valid scene: what a run does next must not throw.
  const std::string canonical = kerf::canonical_json(scene);
  (void)kerf::canonical_json(scene, kerf::CanonicalPart::kPhysicsOnly);
  (void)kerf::wire_saw_spec(scene);
  // The record's scene is read back on a resume (kerf-sim run --resume): the same text again.
  const kerf::v1::Scene reread = kerf::resolve_defaults(kerf::parse_scene_json(canonical, "canonical"));
  if (kerf::canonical_json(reread) != canonical) __builtin_trap();
  return 0;
}
