// A choice (an enum field of the scene) by its name: JSON and --set write exactly the enum
// value's name ("velocity_verlet"), never its number.
#pragma once

#include <string>
#include <string_view>

#include <google/protobuf/descriptor.h>

namespace kerf {

// "velocity_verlet, gear5": the names a choice allows, in the order of scene.proto.
std::string choice_names(const google::protobuf::EnumDescriptor* choice);

// The value named `name`, or SceneError "path = 'name' is not known; allowed: ...".
const google::protobuf::EnumValueDescriptor& choice_named(const google::protobuf::EnumDescriptor* choice,
                                                          std::string_view name, const std::string& path);
// The refusal itself, for a value that is not a name at all; `shown` is the value as the input
// wrote it (a JSON number is shown bare).
[[noreturn]] void refuse_choice(const google::protobuf::EnumDescriptor* choice, const std::string& shown,
                                const std::string& path);

}  // namespace kerf
