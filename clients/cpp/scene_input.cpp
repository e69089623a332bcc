#include "scene_input.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "kerf/json/scene_choices.h"

namespace kerf::client {

kerf::v1::Scene parse_scene_json(std::string_view json, std::string_view source) {
  // A choice by its names alone, each refused with the names it allows.
  if (const std::optional<ChoiceRefusal> refusal = refused_choice(json)) {
    std::string message(source);
    message.append(": ").append(refusal->message);
    throw InputError(message);
  }
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a misspelt key must not be silently dropped
  kerf::v1::Scene scene;
  const auto status =
      google::protobuf::util::JsonStringToMessage(std::string(json), &scene, options);
  if (!status.ok()) {
    std::string message(source);
    message.append(": not a valid scene: ").append(std::string(status.message()));
    throw InputError(message);
  }
  return scene;
}

kerf::v1::Scene read_scene_file(const std::string& path) {
  std::stringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
    return parse_scene_json(text.str(), "<stdin>");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::string message = "cannot read scene file '";
    message.append(path).append("': ").append(std::strerror(errno));
    throw InputError(message);
  }
  text << file.rdbuf();
  if (file.bad()) {
    std::string message = "error reading scene file '";
    message.append(path).append("'");
    throw InputError(message);
  }
  return parse_scene_json(text.str(), path);
}

}  // namespace kerf::client
