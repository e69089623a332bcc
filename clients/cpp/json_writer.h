// A small JSON writer: the CLI's --json output is read by scripts and the end-to-end tests,
// so strings are escaped fully (quotes, backslash, every control character) and numbers are
// spelled exactly (the shortest text that reads back as the same double). Commas and the
// key/value alternation are tracked here so that callers cannot get them wrong.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kerf::client {

// `s` as a JSON string literal, quotes included. UTF-8 passes through unchanged.
std::string json_quote(std::string_view s);

// A double as JSON: the shortest round-trip spelling; null for NaN and infinities, which
// JSON cannot spell.
std::string json_number(double x);

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  // In an object, the key of the next value.
  JsonWriter& key(std::string_view name);

  JsonWriter& string(std::string_view s);
  JsonWriter& number(double x);
  JsonWriter& integer(std::int64_t x);
  JsonWriter& boolean(bool b);
  JsonWriter& null();
  // Text that is already JSON (RunResult.json, protobuf's JSON of a scene), embedded as is;
  // empty text becomes null.
  JsonWriter& raw(std::string_view json);

  // The text so far; complete once every object and array is closed.
  const std::string& str() const { return out_; }

 private:
  void before_value();

  std::string out_;
  // One entry per open object or array: whether it already holds an element.
  std::vector<bool> has_element_;
  bool after_key_ = false;
};

}  // namespace kerf::client
