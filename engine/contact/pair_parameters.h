// From two bodies' materials, sizes and masses to the constants of one contact pair:
// the pair rules of docs/model.md section 2, each a named, documented choice.
#pragma once

#include "contact/material.h"

namespace kerf {

// One side of a contact as the pair rules see it.
struct ContactSide {
  const Material* material = nullptr;
  // d_i, m: the size that sets the particle stiffness k = Y d f. Walls (wire, surface) pass
  // the partner grain's size, as docs/model.md says.
  double stiffness_size = 0.0;
  double mass = 0.0;            // kg; +inf for fixed or prescribed bodies
  double contact_length = 0.0;  // a_i, m: mean centroid-to-vertex distance
  // The contact's length out of plane, m: the body's depth (a grain is a prism of depth d;
  // walls pass the partner grain's). 0: not given (then no contact of this side yields).
  double depth = 0.0;
};

enum class PairStiffnessRule {
  kSeries,          // k = k_i k_j / (k_i + k_j): two springs in series (default)
  kArithmeticMean,  // k = (k_i + k_j) / 2
};

enum class PairFrictionRule {
  kMinimum,         // mu = min(mu_i, mu_j) (default)
  kArithmeticMean,  // mu = (mu_i + mu_j) / 2
};

// What the normal dashpot b = 2 zeta sqrt(m k) is sized on (docs/model.md section 2.3).
enum class DampingSizing {
  // k = k_n chord / (a_i + a_j), the contact's own tangent stiffness, evaluated every step,
  // with zeta matched to the overlap's shape (flat face or corner): every contact rebounds
  // with the nominal restitution, and a corner's dashpot vanishes at first touch (default).
  kContactStiffness,
  // k = k_n, fixed for the pair: a corner is nearly critically damped and a flat face
  // under-damped (kerf-model-2).
  kNormalStiffness,
};

// The normal law of a contact with a material that has a hardness (the silicon surface).
enum class SurfaceLaw {
  // Loads plastically at the hardness, F = H D chord, unloads and reloads elastically at the
  // pair's plane-strain modulus, k_e = E* D; the plastic work is dissipated (default; docs/model.md
  // section 2.4).
  kPlastic,
  // The overlap-area law of every other contact (kerf-model-2).
  kArea,
};

struct ContactRules {
  PairStiffnessRule stiffness_rule = PairStiffnessRule::kSeries;
  PairFrictionRule friction_rule = PairFrictionRule::kMinimum;
  // k_n = Y d * stiffness_size_fraction per particle (the paper: 1/10).
  double stiffness_size_fraction = 0.1;
  // Normal damping is set from a restitution coefficient (of a linear spring-dashpot with
  // the pair's k_n and reduced mass), or directly from a damping ratio when that is > 0.
  double normal_restitution = 0.5;
  double damping_ratio = 0.0;
  // Tangential dashpot: b_t = 2 zeta_t sqrt(m_eff k_t) with zeta_t = zeta * this factor.
  double tangential_damping_factor = 1.0;
  // Damping may not pull the bodies together: Fn = max(0, elastic + damping).
  bool clamp_tensile_normal_force = true;
  DampingSizing damping_sizing = DampingSizing::kContactStiffness;
  SurfaceLaw surface_law = SurfaceLaw::kPlastic;
};

// Throws std::invalid_argument naming the field, its value and the allowed range. Refuses
// over-damping: a damping ratio >= 1 (restitution 0) is not a collision any more; and, with
// the dashpot sized on the contact's stiffness and clamped, a restitution below
// minimum_clamped_restitution(), which no flat face can realise.
void validate_contact_rules(const ContactRules& rules);
double minimum_clamped_restitution();  // 0.136

// zeta = -ln(e) / sqrt(pi^2 + ln(e)^2), and its inverse e = exp(-pi zeta / sqrt(1 - zeta^2)).
double damping_ratio_for_restitution(double restitution);
double restitution_for_damping_ratio(double damping_ratio);

// The rules with what follows from them once for every pair: the damping ratios that give a
// flat face (force ~ depth) and a corner (force ~ depth^2) the nominal restitution.
struct ContactModel {
  ContactRules rules;
  double damping_ratio_flat = 0.0;
  double damping_ratio_corner = 0.0;
};
// Validates the rules. A few milliseconds (contact/restitution.h): once per world.
ContactModel make_contact_model(const ContactRules& rules);

enum class NormalLaw {
  kArea,     // Fn = k_n A0 / (a_i + a_j) + b vn
  kPlastic,  // SurfaceLaw::kPlastic
};

struct PairParameters {
  double normal_stiffness = 0.0;      // k_n, N/m (applied to the length A0/(a_i+a_j))
  double tangential_stiffness = 0.0;  // k_t, N/m
  double normal_damping = 0.0;        // b_n, N s/m
  double tangential_damping = 0.0;    // b_t, N s/m
  double friction = 0.0;              // mu
  double contact_length_sum = 0.0;    // a_i + a_j, m
  double effective_mass = 0.0;        // m_i m_j / (m_i + m_j), kg
  double damping_ratio = 0.0;         // zeta (of a flat face, with kContactStiffness)
  bool clamp_tensile_normal_force = true;
  NormalLaw law = NormalLaw::kArea;
  DampingSizing damping_sizing = DampingSizing::kNormalStiffness;
  // kContactStiffness: b = zeta(shape) * damping_scale * sqrt(chord), where
  // damping_scale = 2 sqrt(m_eff k_n / (a_i + a_j)); zeta runs from damping_ratio (flat) to
  // damping_ratio_corner.
  double damping_ratio_corner = 0.0;
  double damping_scale = 0.0;         // N s/m^1.5
  // kPlastic: the yield force per unit chord H D, the elastic stiffness E* D and its dashpot.
  double yield_force_per_chord = 0.0;  // N/m
  double elastic_stiffness = 0.0;      // N/m
  double elastic_damping = 0.0;        // N s/m
};

PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j, const ContactModel& model);
// The same from the rules (builds the ContactModel each call: for tests and tools).
PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j,
                                    const ContactRules& rules);

}  // namespace kerf
