// The slurry (docs/model.md sections 1 and 3): a stationary laminar Couette flow between the
// surface (at rest) and the wire, and the constants of the fluid.
//
//   u(y) = wire_speed * (y - y_surface) / h,   h = y_wire - y_surface,   g = wire_speed / h
//
// The flow is prescribed: the grains do not feed back on it (docs/model.md section 1), so it is
// a plain value the step loop rebuilds whenever the wire moves in y. u is the straight line
// everywhere, also outside the gap: a grain that dips below the mean surface line sees it
// continued (u < 0 there for wire_speed > 0), as docs/model.md defines u for all y.
#pragma once

namespace kerf {

struct CouetteFlow {
  double y_surface = 0.0;   // m, where the fluid is at rest (the mean surface line)
  double y_wire = 0.0;      // m, where the fluid moves with the wire
  double wire_speed = 0.0;  // m/s, the wire's x-velocity, signed (> 0: along +x)

  double gap() const { return y_wire - y_surface; }                 // h, m
  double shear_rate() const { return wire_speed / gap(); }          // g = du/dy, 1/s
  double u(double y) const { return wire_speed * (y - y_surface) / gap(); }  // m/s
};

struct SlurryProperties {
  double viscosity = 0.06;        // eta, Pa s (Table 2)
  double density = 1120.0;        // rho_f, kg/m^3: not in the paper, the model's choice (PEG-200)
  double drag_coefficient = 1.1;  // c_d, 1 (a flat plate, docs/model.md section 3)

  double kinematic_viscosity() const { return viscosity / density; }  // nu_f, m^2/s
};

// Both throw std::invalid_argument naming the field, its value and the allowed range.
// Every field must be finite; viscosity, density and drag_coefficient > 0; the gap
// h = y_wire - y_surface > 0. wire_speed may have either sign (0: fluid at rest).
void validate_slurry_properties(const SlurryProperties& p);
void validate_couette_flow(const CouetteFlow& f);

}  // namespace kerf
