// Reading a scene file for `kerf submit`. The client parses the JSON itself (protobuf's JSON
// mapping, unknown keys refused, choices by their names alone, as kerf-sim does), so a misspelt
// key or choice is reported with the file's name before anything is sent; the server then
// resolves and validates the values.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "kerf/v1/scene.pb.h"

namespace kerf::client {

// A scene file that cannot be read or is not a scene: exit code 2, no usage text.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `json` as a scene; `source` names it in the error ("scene.json: ...").
kerf::v1::Scene parse_scene_json(std::string_view json, std::string_view source);

// The file at `path` ("-": standard input) as a scene.
kerf::v1::Scene read_scene_file(const std::string& path);

}  // namespace kerf::client
