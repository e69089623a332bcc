// An allowed interval of a scene number, with open or closed ends, and its refusal in the
// house format: "wire.speed_m_per_s = -3 is out of range; allowed (0, 100] m/s".
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "kerf/v1/parameter.pb.h"

namespace kerf {

struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string suffix;  // unit and note, after the interval: "um (0: ds50 of the grit)"

  bool contains(double x) const;
  std::string interval() const;  // "(0, 100]"
  std::string text() const;      // "(0, 100] m/s"
};

// The range a parameter's (param) option declares, or none when it declares neither end.
std::optional<NumberRange> declared_range(const kerf::v1::Parameter& definition);

// Throws SceneError naming the path, the value and the range when the value is outside.
void check_in_range(const std::string& path, double value, const NumberRange& range);

}  // namespace kerf
