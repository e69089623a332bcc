#include "kerf/json/scene_choices.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "kerf/v1/scene.pb.h"

namespace kerf {

namespace pb = google::protobuf;

namespace {

// A JSON key is a field's name or its lowerCamelCase JSON name, as protobuf's reading takes both.
const pb::FieldDescriptor* field_of_key(const pb::Descriptor* d, const std::string& key) {
  if (const pb::FieldDescriptor* f = d->FindFieldByName(key)) return f;
  for (int k = 0; k < d->field_count(); ++k) {
    if (d->field(k)->json_name() == key) return d->field(k);
  }
  return nullptr;
}

std::optional<ChoiceRefusal> refused_in(const pb::Value& json, const pb::Descriptor* d, const std::string& prefix) {
  if (json.kind_case() != pb::Value::kStructValue) return std::nullopt;
  for (const auto& [key, value] : json.struct_value().fields()) {
    const pb::FieldDescriptor* f = field_of_key(d, key);
    if (f == nullptr || value.kind_case() == pb::Value::kNullValue) continue;  // left to protobuf
    const std::string path = prefix + f->name();
    if (f->message_type() != nullptr) {
      if (auto refusal = refused_in(value, f->message_type(), path + ".")) return refusal;
    } else if (f->enum_type() != nullptr) {
      if (value.kind_case() == pb::Value::kStringValue) {
        if (f->enum_type()->FindValueByName(value.string_value()) != nullptr) continue;
        return ChoiceRefusal{path, choice_refusal(path, "'" + value.string_value() + "'", f->enum_type())};
      }
      std::string shown;
      (void)pb::util::MessageToJsonString(value, &shown);
      return ChoiceRefusal{path, choice_refusal(path, shown, f->enum_type())};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ChoiceRefusal> refused_choice(std::string_view json) {
  pb::Value parsed;
  if (!pb::util::JsonStringToMessage(std::string(json), &parsed).ok()) return std::nullopt;
  return refused_in(parsed, kerf::v1::Scene::descriptor(), "");
}

std::string choice_names(const pb::EnumDescriptor* choice) {
  std::string names;
  for (int k = 0; k < choice->value_count(); ++k) names.append(k ? ", " : "").append(choice->value(k)->name());
  return names;
}

std::string choice_refusal(const std::string& path, const std::string& shown, const pb::EnumDescriptor* choice) {
  return path + " = " + shown + " is not known; allowed: " + choice_names(choice);
}

}  // namespace kerf
