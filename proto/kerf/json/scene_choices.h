// The choices of a scene's JSON text, checked by name: a choice (an enum field of kerf.v1.Scene)
// is written as exactly one of its value names. protobuf's JSON reading would also take the
// value's number, and refuses a bad name without saying which names there are. Shared by
// kerf-sim and the server (engine/spec) and the kerf client, which read scene files alike.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <google/protobuf/descriptor.h>

namespace kerf {

struct ChoiceRefusal {
  std::string path;     // "numerics.integrator"
  std::string message;  // "numerics.integrator = 'euler' is not known; allowed: velocity_verlet, gear5"
};

// The first choice in `json` that is not one of its names; none when all are, and none when
// `json` is not a JSON object (the scene's own reading then says what is wrong).
std::optional<ChoiceRefusal> refused_choice(std::string_view json);

// "velocity_verlet, gear5": the names a choice allows, in the order of scene.proto.
std::string choice_names(const google::protobuf::EnumDescriptor* choice);

// The refusal's text; `shown` is the value as written ("'euler'", or a bare number).
std::string choice_refusal(const std::string& path, const std::string& shown,
                           const google::protobuf::EnumDescriptor* choice);

}  // namespace kerf
