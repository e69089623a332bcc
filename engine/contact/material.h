// Materials: the per-body constants of the contact law (docs/model.md section 6, Table 2).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kerf {

struct Material {
  std::string name;
  double density = 0.0;          // rho, kg/m^3
  double youngs_modulus = 0.0;   // Y, Pa
  double poisson_ratio = 0.0;    // nu, 1 (not in the paper: a documented choice)
  double friction = 0.0;         // mu, 1
  // Brittle materials only (the surface); zero for the others.
  double fracture_toughness = 0.0;  // K_Ic, Pa sqrt(m)
  double critical_force = 0.0;      // F_crit, N
  double vickers_hardness = 0.0;    // HV, Pa
};

// The paper's materials: "SiC" (grains), "steel" (wire), "Si" (surface).
const std::vector<Material>& builtin_materials();
std::optional<Material> find_builtin_material(std::string_view name);
// The built-in material itself (it lives as long as the program); throws
// std::invalid_argument naming the unknown material and the known ones.
const Material& builtin_material(std::string_view name);

// Throws std::invalid_argument naming the material, the field, its value and the allowed
// range when a (user-defined) material is out of range.
void validate_material(const Material& m);

}  // namespace kerf
