// The damping ratio that makes a contact rebound with a given restitution, whatever its shape
// (docs/model.md section 2.3).
//
// A contact whose elastic force grows as a power of the penetration, F = K x^n, with a dashpot
// sized on its own tangent stiffness, b = 2 zeta sqrt(m dF/dx), has no length or time scale
// but the impact's: in the units x* = (m v^2 / K)^(1 / (n + 1)) and x* / v it is
//
//     x'' = -(x^n + 2 zeta sqrt(n x^(n - 1)) x'),   x(0) = 0,  x'(0) = 1,
//
// (optionally clamped at zero: the dashpot never pulls), so its restitution depends on zeta and
// n alone, not on the speed, the mass or K. A flat face (the overlap a strip of constant
// chord) is n = 1, the linear spring-dashpot; a corner (a triangle, chord ~ depth) is n = 2.
// The same zeta gives them different restitutions (0.55 and 0.51 for zeta 0.2155 with the
// clamp, where the unclamped linear law gives 0.5), so each exponent gets its own zeta.
//
// The restitution is measured by integrating the equation above (classical Runge-Kutta,
// fixed steps, deterministic), and zeta is found by the Illinois method. A few milliseconds:
// this runs once per world, not per pair.
#pragma once

namespace kerf {

// The restitution of the dimensionless contact above, for zeta in [0, 1) and n in [1, 2].
// Throws std::invalid_argument outside those ranges.
double power_law_restitution(double damping_ratio, double exponent, bool clamp_tensile);

// The zeta in [0, 1) whose power_law_restitution is `restitution` (in (0, 1]) to ~1e-10
// (remembered: each is solved once per process). Below lowest_reachable_restitution (a
// clamped contact cannot rebound slower, however damped: the clamp lets it go once the
// dashpot would pull), the zeta nearest critical. Throws std::invalid_argument naming the
// value and the allowed range.
double damping_ratio_for_power_law(double restitution, double exponent, bool clamp_tensile);

// The restitution at zeta 0.999: 0.136 for a clamped flat face, 0.111 for a clamped corner,
// ~0 unclamped.
double lowest_reachable_restitution(double exponent, bool clamp_tensile);

}  // namespace kerf
