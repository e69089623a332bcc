// The text of a JSON value, as kerf writes it everywhere but the canonical scene text
// (engine spec/canonical_json.h, whose spelling is the cache key's contract): nlohmann's
// compact form, numbers in their shortest round-trip spelling, and bytes that are not UTF-8
// (an echoed file name, say) replaced by U+FFFD rather than failing the whole answer.
// Header-only, beside the messages, so that the engine's programs, the server and the clients
// (which depend on proto/ only) write JSON one way.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace kerf {

inline std::string json_text(const nlohmann::ordered_json& value) {
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

// A number as JSON: null when it is not finite, which JSON cannot spell.
inline nlohmann::ordered_json json_number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace kerf
