#include "spec/choice_names.h"

#include "spec/scene_error.h"

namespace kerf {

namespace pb = google::protobuf;

std::string choice_names(const pb::EnumDescriptor* choice) {
  std::string names;
  for (int k = 0; k < choice->value_count(); ++k) names += (k ? ", " : "") + choice->value(k)->name();
  return names;
}

const pb::EnumValueDescriptor& choice_named(const pb::EnumDescriptor* choice, std::string_view name,
                                            const std::string& path) {
  const pb::EnumValueDescriptor* value = choice->FindValueByName(std::string(name));
  if (value == nullptr) refuse_choice(choice, "'" + std::string(name) + "'", path);
  return *value;
}

void refuse_choice(const pb::EnumDescriptor* choice, const std::string& shown, const std::string& path) {
  throw SceneError(path, path + " = " + shown + " is not known; allowed: " + choice_names(choice));
}

}  // namespace kerf
