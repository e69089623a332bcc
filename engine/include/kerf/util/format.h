// Numbers in messages: the shortest text that reads back as the same double ("0.6", not
// "0.59999999999999998"), so an error names exactly the value it refused.
#pragma once

#include <charconv>
#include <string>

namespace kerf {

inline std::string format_number(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

}  // namespace kerf
