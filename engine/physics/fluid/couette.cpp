#include "physics/fluid/couette.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

namespace {

[[noreturn]] void out_of_range(const char* what, const char* field, double value,
                               const char* unit, const char* range_text) {
  std::ostringstream s;
  s << what << ": " << field << " = " << format_number(value);
  if (*unit != '\0') s << ' ' << unit;
  s << " is out of range; allowed " << range_text;
  throw std::invalid_argument(s.str());
}

void require_positive(const char* what, const char* field, double value, const char* unit,
                      const char* range_text) {
  if (!(std::isfinite(value) && value > 0.0)) out_of_range(what, field, value, unit, range_text);
}

void require_finite(const char* what, const char* field, double value, const char* unit) {
  if (!std::isfinite(value)) out_of_range(what, field, value, unit, "any finite value");
}

}  // namespace

void validate_slurry_properties(const SlurryProperties& p) {
  const char* what = "slurry properties";
  require_positive(what, "viscosity", p.viscosity, "Pa s", "(0, inf) Pa s");
  require_positive(what, "density", p.density, "kg/m^3", "(0, inf) kg/m^3");
  require_positive(what, "drag_coefficient", p.drag_coefficient, "", "(0, inf)");
}

void validate_couette_flow(const CouetteFlow& f) {
  const char* what = "couette flow";
  require_finite(what, "y_surface", f.y_surface, "m");
  require_finite(what, "y_wire", f.y_wire, "m");
  require_finite(what, "wire_speed", f.wire_speed, "m/s");
  const double h = f.gap();
  if (!(std::isfinite(h) && h > 0.0)) {
    std::ostringstream s;
    s << what << ": gap h = y_wire - y_surface = " << format_number(h)
      << " m is out of range; allowed (0, inf) m, the wire above the surface (y_surface = "
      << format_number(f.y_surface) << " m, y_wire = " << format_number(f.y_wire) << " m)";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace kerf
