// The one JSON spelling of kerf's messages, for every program that prints one: kerf-sim run
// --json, the result store's text, the kerf CLI and the HTTP gateway. It is protobuf's JSON
// mapping with the proto field names, in the order the .proto declares them, with three
// differences that make it a reader's JSON rather than a wire format:
// - 64-bit integers are numbers, not strings (a JSON reader takes them as doubles, exact to
//   2^53, beyond any count kerf keeps; a seed above that is rounded in the text only);
// - every field is there: a plain proto3 field with its value, zero included, and a field with
//   presence (an optional, a message) that is unset as null;
// - a double that is not finite is null (JSON cannot spell it).
// protobuf's JSON parser reads the text back (null is "unset"), so a printed scene is a scene
// file.
#pragma once

#include <string>

#include <google/protobuf/message.h>
#include <nlohmann/json.hpp>

namespace kerf {

nlohmann::ordered_json message_json(const google::protobuf::Message& message);
std::string message_json_text(const google::protobuf::Message& message);  // compact, one line

}  // namespace kerf
