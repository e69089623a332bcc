// Parsing of the values that follow options: k=v pairs, numbers, job states, ranges. Each
// refuses the whole text or nothing (no "12abc" read as 12) and throws UsageError naming the
// option and the text it refused.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "kerf/v1/service.pb.h"

namespace kerf::client {

// A command-line mistake: exit code 2 and the verb's usage.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// --range FIELD=MIN:MAX; a bound left empty is open (but not both).
struct RangeSpec {
  std::string field;
  std::optional<double> min;
  std::optional<double> max;
};

// "key=value" with a non-empty key; the value may be empty.
std::pair<std::string, std::string> parse_key_value(std::string_view option, std::string_view text);

// An integer in [min, max], decimal.
std::int64_t parse_integer(std::string_view option, std::string_view text, std::int64_t min,
                           std::int64_t max);

// A finite double (1e-4, -3, +2.5, 0x1p-3 is refused).
double parse_finite_double(std::string_view option, std::string_view text);

// "FIELD=MIN:MAX", "FIELD=MIN:", "FIELD=:MAX"; MIN <= MAX.
RangeSpec parse_range(std::string_view text);

// A job state by name, either case ("running", "SUCCEEDED"); UNKNOWN is refused.
kerf::v1::JobState::Value parse_job_state(std::string_view text);

}  // namespace kerf::client
