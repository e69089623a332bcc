#include "physics/fracture/fragment.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {

namespace {

void require_length(const char* field, double value, bool zero_allowed) {
  const bool ok = std::isfinite(value) && (zero_allowed ? value >= 0.0 : value > 0.0);
  if (ok) return;
  throw std::invalid_argument(std::string("rectangular_fragment: ") + field + " = " + format_number(value) +
                              " m is out of range; allowed " + (zero_allowed ? "[0, inf) m" : "(0, inf) m"));
}

std::string text(Vec2 v) { return "(" + format_number(v.x) + ", " + format_number(v.y) + ")"; }

}  // namespace

void validate_fragment_parameters(const FragmentParameters& p) {
  if (!(std::isfinite(p.clearance_factor) && p.clearance_factor >= 0.0)) {
    throw std::invalid_argument("fragment parameters: clearance_factor = " + format_number(p.clearance_factor) +
                                " is out of range; allowed [0, inf)");
  }
}

Fragment rectangular_fragment(Vec2 contact_point, Vec2 surface_normal, double half_length, double depth,
                              double clearance) {
  if (!is_finite(contact_point)) {
    throw std::invalid_argument("rectangular_fragment: contact_point = " + text(contact_point) +
                                " is not finite");
  }
  const double length = norm(surface_normal);
  if (!is_finite(surface_normal) || !(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("rectangular_fragment: surface_normal = " + text(surface_normal) +
                                " is not a usable direction; it must be finite and non-zero");
  }
  require_length("half_length", half_length, false);
  require_length("depth", depth, false);
  require_length("clearance", clearance, true);
  const Vec2 n = (1.0 / length) * surface_normal;
  const Vec2 t{n.y, -n.x};
  const std::array<Vec2, 4> corners = {
      -half_length * t - depth * n,     // bottom-left
      half_length * t - depth * n,      // bottom-right
      half_length * t + clearance * n,  // top-right
      -half_length * t + clearance * n, // top-left
  };
  return {contact_point, ConvexPolygon::validated(corners, "rectangular_fragment")};
}

Fragment indentation_fragment(Vec2 contact_point, Vec2 surface_normal, double normal_force,
                              const IndentationParameters& indentation, const FragmentParameters& fragment) {
  validate_fragment_parameters(fragment);
  if (!(std::isfinite(normal_force) && normal_force > 0.0)) {
    throw std::invalid_argument("indentation_fragment: normal_force = " + format_number(normal_force) +
                                " N is out of range; allowed (0, inf) N (a zero force has no fragment)");
  }
  const double depth = lateral_crack_depth(normal_force, indentation);
  return rectangular_fragment(contact_point, surface_normal, fragment_half_length(normal_force, indentation),
                              depth, fragment.clearance_factor * depth);
}

}  // namespace kerf
