// A string as a JSON string literal for the canonical scene text (spec/canonical_json.h):
// quotes and backslashes escaped, control characters as \u00XX, everything else (UTF-8
// included) as it is. This spelling is part of the cache key, so it is kerf's own code; every
// other JSON kerf writes goes through nlohmann's (kerf/json/json_text.h).
#pragma once

#include <string>
#include <string_view>

namespace kerf {

inline std::string json_string(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('"');
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out.append("\\u00");
      out.push_back(kHex[(c >> 4) & 0xf]);
      out.push_back(kHex[c & 0xf]);
    } else {
      out.push_back(c);
    }
  }
  out.push_back('"');
  return out;
}

}  // namespace kerf
