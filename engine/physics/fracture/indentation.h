// Indentation fracture of the silicon surface under a grain (docs/model.md section 4, Eq. 10-15):
// how far the lateral crack of a normal force FN runs along the surface, how deep it lies, and
// how deep the median crack reaches. Pure functions of the force and a validated parameter set.
//
//   lateral crack length  lc   = beta_n * FN^n_n                       (Moeller et al., Si)
//   lateral crack depth   hc   = beta_Si * (pi sqrt(2) / cot psi)^(-1/3) * sqrt(alpha FN / HV) / 2
//   median crack depth    hc_m = (eps * FN / K_Ic)^(2/3)     (Lawn-Fuller, eps = 1 / beta0)
//
// At FN = 0.05 N with the defaults: lc = 1.08 um, hc = 2.48 um, hc_m = 3.98 um.
// The median crack is not removed; it is subsurface damage, for reports.
#pragma once

#include "contact/material.h"

namespace kerf {

// Whether the paper's lc is the full length of the removed fragment along the surface or its
// half-length: the paper does not say (docs/model.md section 4, a choice).
enum class LateralLengthMeaning {
  kHalfLength,  // the fragment spans 2 lc, centred on the contact point (docs/model.md default)
  kFullLength,  // the fragment spans lc
};

struct IndentationParameters {
  double beta_n_um = 13.75;           // lateral crack length coefficient, um / N^n_n
  double n_n = 0.85;                  // lateral crack length exponent, 1
  double beta_si = 2.65;              // plastic-zone coefficient of silicon, 1
  double alpha = 2.0;                 // indenter shape factor, 1 (2: Vickers)
  double psi_deg = 45.0;              // indenter angle psi, degrees
  double vickers_hardness = 10.6e9;   // HV, Pa
  double eps = 1.0 / 7.0;             // median crack factor 1 / beta0, 1 (beta0 = 7: Vickers)
  double fracture_toughness = 0.9e6;  // K_Ic, Pa sqrt(m) (Table 2: 9.0e5)
  double critical_force = 0.03;       // F_crit, N: smaller peaks remove nothing
  LateralLengthMeaning lc_meaning = LateralLengthMeaning::kHalfLength;
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_indentation_parameters(const IndentationParameters& p);

// The defaults with the brittle constants (K_Ic, F_crit, HV) of `surface`, e.g. the built-in
// "Si". Validates both the material and the result.
IndentationParameters indentation_parameters_for(const Material& surface);

// Each takes the normal force FN in N (finite, >= 0) and returns metres. Each validates its
// input and throws std::invalid_argument if either is out of range (these run once per
// removal event, not per step).
double lateral_crack_length(double normal_force, const IndentationParameters& p = {});
double lateral_crack_depth(double normal_force, const IndentationParameters& p = {});
double median_crack_depth(double normal_force, const IndentationParameters& p = {});
// Half the fragment's extent along the surface: lc or lc / 2, after p.lc_meaning.
double fragment_half_length(double normal_force, const IndentationParameters& p = {});

// All of the above for one force.
struct IndentationCracks {
  double normal_force = 0.0;          // FN, N
  double lateral_length = 0.0;        // lc, m
  double lateral_depth = 0.0;         // hc, m
  double median_depth = 0.0;          // hc_m, m
  double fragment_half_length = 0.0;  // m
  bool above_critical = false;        // FN > F_crit
};
IndentationCracks indentation_cracks(double normal_force, const IndentationParameters& p = {});

}  // namespace kerf
