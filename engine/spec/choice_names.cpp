#include "spec/choice_names.h"

#include "kerf/json/scene_choices.h"
#include "kerf/spec/scene_error.h"

namespace kerf {

namespace pb = google::protobuf;

const pb::EnumValueDescriptor& choice_named(const pb::EnumDescriptor* choice, std::string_view name,
                                            const std::string& path) {
  const pb::EnumValueDescriptor* value = choice->FindValueByName(std::string(name));
  if (value == nullptr) throw SceneError(path, choice_refusal(path, "'" + std::string(name) + "'", choice));
  return *value;
}

}  // namespace kerf
