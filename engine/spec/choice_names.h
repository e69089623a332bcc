// A choice (an enum field of the scene) by its name, as --set writes it: exactly the enum
// value's name ("velocity_verlet"), never its number. JSON text is checked alike
// (kerf/json/scene_choices.h).
#pragma once

#include <string>
#include <string_view>

#include <google/protobuf/descriptor.h>

namespace kerf {

// The value named `name`, or SceneError "path = 'name' is not known; allowed: ...".
const google::protobuf::EnumValueDescriptor& choice_named(const google::protobuf::EnumDescriptor* choice,
                                                          std::string_view name, const std::string& path);

}  // namespace kerf
