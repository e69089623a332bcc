#include "spec/number_range.h"

#include <cmath>

#include "kerf/spec/scene_error.h"
#include "kerf/util/format.h"

namespace kerf {

bool NumberRange::contains(double x) const {
  return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

std::string NumberRange::interval() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
}

std::string NumberRange::text() const { return interval() + (suffix.empty() ? "" : " ") + suffix; }

std::optional<NumberRange> declared_range(const kerf::v1::Parameter& d) {
  if (!d.has_min() && !d.has_max()) return std::nullopt;
  NumberRange range;
  if (d.has_min()) range.lo = d.min();
  if (d.has_max()) range.hi = d.max();
  range.lo_open = d.min_exclusive();
  range.hi_open = d.max_exclusive();
  range.suffix = d.unit();
  if (!d.range_note().empty()) range.suffix += (range.suffix.empty() ? "" : " ") + d.range_note();
  return range;
}

void check_in_range(const std::string& path, double value, const NumberRange& range) {
  if (!range.contains(value)) {
    throw SceneError(path, path + " = " + format_number(value) + " is out of range; allowed " + range.text());
  }
}

}  // namespace kerf
