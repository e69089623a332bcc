#include "option_values.h"

#include <cctype>
#include <charconv>
#include <cmath>


namespace kerf::client {

namespace {

[[noreturn]] void refuse(std::string_view option, std::string_view text, std::string_view why) {
  std::string message(option);
  message.append(" '").append(text).append("': ").append(why);
  throw UsageError(message);
}

// from_chars reads no leading '+', which people do write ("+1e-4").
std::string_view without_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
    return text.substr(1);
  }
  return text;
}

bool read_double(std::string_view text, double& value) {
  text = without_plus(text);
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value,
                                            std::chars_format::general);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

}  // namespace

std::pair<std::string, std::string> parse_key_value(std::string_view option, std::string_view text) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos) refuse(option, text, "must read key=value");
  if (eq == 0) refuse(option, text, "the key before '=' is empty");
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

std::int64_t parse_integer(std::string_view option, std::string_view text, std::int64_t min,
                           std::int64_t max) {
  const std::string_view digits = without_plus(text);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || error == std::errc::invalid_argument ||
      end != digits.data() + digits.size()) {
    refuse(option, text, "not an integer");
  }
  if (error == std::errc::result_out_of_range || value < min || value > max) {
    std::string why = "out of range [";
    why.append(std::to_string(min)).append(", ").append(std::to_string(max)).append("]");
    refuse(option, text, why);
  }
  return value;
}

double parse_finite_double(std::string_view option, std::string_view text) {
  double value = 0.0;
  if (!read_double(text, value)) refuse(option, text, "not a finite number");
  return value;
}

RangeSpec parse_range(std::string_view text) {
  constexpr std::string_view kOption = "--range";
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos) refuse(kOption, text, "must read FIELD=MIN:MAX");
  if (eq == 0) refuse(kOption, text, "the field before '=' is empty");
  const std::string_view bounds = text.substr(eq + 1);
  const size_t colon = bounds.find(':');
  if (colon == std::string_view::npos || bounds.find(':', colon + 1) != std::string_view::npos) {
    refuse(kOption, text, "the bounds must read MIN:MAX, either one may be left empty");
  }
  RangeSpec range;
  range.field = std::string(text.substr(0, eq));
  const std::string_view low = bounds.substr(0, colon);
  const std::string_view high = bounds.substr(colon + 1);
  if (low.empty() && high.empty()) refuse(kOption, text, "give at least one bound");
  double value = 0.0;
  if (!low.empty()) {
    if (!read_double(low, value)) refuse(kOption, text, "the lower bound is not a finite number");
    range.min = value;
  }
  if (!high.empty()) {
    if (!read_double(high, value)) refuse(kOption, text, "the upper bound is not a finite number");
    range.max = value;
  }
  if (range.min && range.max && *range.min > *range.max) {
    refuse(kOption, text, "the lower bound is above the upper bound");
  }
  return range;
}

kerf::v1::JobState::Value parse_job_state(std::string_view text) {
  std::string upper(text);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  kerf::v1::JobState::Value state = kerf::v1::JobState::UNKNOWN;
  if (!kerf::v1::JobState::Value_Parse(upper, &state) || state == kerf::v1::JobState::UNKNOWN) {
    refuse("--state", text,
           "not a job state (CACHE_CHECK, QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED)");
  }
  return state;
}

}  // namespace kerf::client
