#include "number_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace kerf::client {

std::string shortest(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

std::string shortest(std::int64_t x) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}

std::string compact(double x) {
  if (!std::isfinite(x)) return shortest(x);
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", x);
  return buffer;
}

std::string utc_time(double unix_s) {
  if (!(unix_s > 0.0) || !std::isfinite(unix_s)) return "-";
  const std::time_t seconds = static_cast<std::time_t>(std::floor(unix_s));
  std::tm parts{};
  if (gmtime_r(&seconds, &parts) == nullptr) return "-";
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &parts);
  return buffer;
}

}  // namespace kerf::client
