#include "kerf/spec/scene_file.h"

#include <charconv>
#include <fstream>
#include <optional>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "kerf/json/scene_choices.h"
#include "spec/choice_names.h"
#include "kerf/spec/scene_error.h"

namespace kerf {

namespace pb = google::protobuf;

kerf::v1::Scene parse_scene_json(std::string_view json, const std::string& source) {
  if (const std::optional<ChoiceRefusal> refusal = refused_choice(json)) {
    throw SceneError(refusal->path, refusal->message);
  }
  kerf::v1::Scene scene;
  pb::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt key must not be silently dropped
  const auto status = pb::util::JsonStringToMessage(std::string(json), &scene, options);
  if (!status.ok()) {
    throw SceneError("", source + ": not a valid scene: " + std::string(status.message()));
  }
  return scene;
}

kerf::v1::Scene load_scene_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw SceneError("", "cannot read scene file '" + path + "'");
  std::stringstream text;
  text << f.rdbuf();
  return parse_scene_json(text.str(), path);
}

namespace {

std::string known_keys(const pb::Descriptor* d) {
  std::string keys;
  for (int k = 0; k < d->field_count(); ++k) {
    if (!keys.empty()) keys += ", ";
    keys += d->field(k)->name();
  }
  return keys;
}

template <class T>
T parse_number(std::string_view text, const std::string& key) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw SceneError(key, key + " = '" + std::string(text) + "' is not a number of the field's type");
  }
  return value;
}

}  // namespace

void apply_override(kerf::v1::Scene& scene, std::string_view assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw SceneError("", "override '" + std::string(assignment) + "' must read key=value");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string_view value = assignment.substr(eq + 1);

  pb::Message* message = &scene;
  std::string_view rest = key;
  std::string walked;
  for (;;) {
    const size_t dot = rest.find('.');
    const std::string name(rest.substr(0, dot));
    const pb::Descriptor* d = message->GetDescriptor();
    const pb::FieldDescriptor* field = d->FindFieldByName(name);
    walked += (walked.empty() ? "" : ".") + name;
    if (field == nullptr || field->is_repeated()) {
      throw SceneError(key, "unknown key '" + walked + "' in --set " + key + "; keys there: " + known_keys(d));
    }
    const pb::Reflection* r = message->GetReflection();
    if (dot != std::string_view::npos) {
      if (field->type() != pb::FieldDescriptor::TYPE_MESSAGE) {
        throw SceneError(key, "'" + walked + "' is a value, not a group of keys");
      }
      message = r->MutableMessage(message, field);
      rest = rest.substr(dot + 1);
      continue;
    }
    switch (field->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(message, field, parse_number<double>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(message, field, parse_number<float>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(message, field, parse_number<uint32_t>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(message, field, parse_number<uint64_t>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_INT32: r->SetInt32(message, field, parse_number<int32_t>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(message, field, parse_number<int64_t>(value, key)); break;
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        if (value != "true" && value != "false") throw SceneError(key, key + " = '" + std::string(value) + "' must be true or false");
        r->SetBool(message, field, value == "true");
        break;
      case pb::FieldDescriptor::CPPTYPE_STRING: r->SetString(message, field, std::string(value)); break;
      case pb::FieldDescriptor::CPPTYPE_ENUM: r->SetEnum(message, field, &choice_named(field->enum_type(), value, key)); break;
      default:
        throw SceneError(key, "'" + walked + "' is a group of keys; set one of: " +
                                  known_keys(field->message_type()));
    }
    return;
  }
}

}  // namespace kerf
