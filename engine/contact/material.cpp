#include "contact/material.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

const std::vector<Material>& builtin_materials() {
  // Table 2 of Liedke & Kuna (2013). Poisson ratios are the model's choice.
  static const std::vector<Material> materials = {
      {"SiC", 3210.0, 3.30e11, 0.17, 0.7, 0.0, 0.0, 0.0},
      {"steel", 7880.0, 2.10e11, 0.29, 0.7, 0.0, 0.0, 0.0},
      {"Si", 2300.0, 1.27e11, 0.22, 0.5, 9.0e5, 0.03, 10.6e9},
  };
  return materials;
}

std::optional<Material> find_builtin_material(std::string_view name) {
  for (const Material& m : builtin_materials()) {
    if (m.name == name) return m;
  }
  return std::nullopt;
}

const Material& builtin_material(std::string_view name) {
  std::string known;
  for (const Material& m : builtin_materials()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw std::invalid_argument("material '" + std::string(name) + "' is not built in; built-in: " + known);
}

namespace {

void require(const Material& m, const char* field, double value, double lo, double hi,
             bool lo_open, const char* range_text) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  std::ostringstream s;
  s << "material '" << m.name << "': " << field << " = " << format_number(value) << " is out of range; allowed "
    << range_text;
  throw std::invalid_argument(s.str());
}

}  // namespace

void validate_material(const Material& m) {
  if (m.name.empty()) throw std::invalid_argument("material: name must not be empty");
  const double inf = INFINITY;
  require(m, "density", m.density, 0.0, inf, true, "(0, inf) kg/m^3");
  require(m, "youngs_modulus", m.youngs_modulus, 0.0, inf, true, "(0, inf) Pa");
  require(m, "poisson_ratio", m.poisson_ratio, -1.0, 0.5, true, "(-1, 0.5]");
  require(m, "friction", m.friction, 0.0, inf, false, "[0, inf)");
  require(m, "fracture_toughness", m.fracture_toughness, 0.0, inf, false, "[0, inf) Pa sqrt(m)");
  require(m, "critical_force", m.critical_force, 0.0, inf, false, "[0, inf) N");
  require(m, "vickers_hardness", m.vickers_hardness, 0.0, inf, false, "[0, inf) Pa");
}

}  // namespace kerf
