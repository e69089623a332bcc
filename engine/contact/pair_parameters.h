// From two bodies' materials, sizes and masses to the constants of one contact pair:
// the pair rules of physics.md section 2, each a named, documented choice.
#pragma once

#include "contact/material.h"

namespace kerf {

// One side of a contact as the pair rules see it.
struct ContactSide {
  const Material* material = nullptr;
  // d_i, m: the size that sets the particle stiffness k = Y d f. Walls (wire, surface) pass
  // the partner grain's size, as physics.md says.
  double stiffness_size = 0.0;
  double mass = 0.0;            // kg; +inf for fixed or prescribed bodies
  double contact_length = 0.0;  // a_i, m: mean centroid-to-vertex distance
};

enum class PairStiffnessRule {
  kSeries,          // k = k_i k_j / (k_i + k_j): two springs in series (default)
  kArithmeticMean,  // k = (k_i + k_j) / 2
};

enum class PairFrictionRule {
  kMinimum,         // mu = min(mu_i, mu_j) (default)
  kArithmeticMean,  // mu = (mu_i + mu_j) / 2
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
};

// Throws std::invalid_argument naming the field, its value and the allowed range. Refuses
// over-damping: a damping ratio >= 1 (restitution 0) is not a collision any more.
void validate_contact_rules(const ContactRules& rules);

// zeta = -ln(e) / sqrt(pi^2 + ln(e)^2), and its inverse e = exp(-pi zeta / sqrt(1 - zeta^2)).
double damping_ratio_for_restitution(double restitution);
double restitution_for_damping_ratio(double damping_ratio);

struct PairParameters {
  double normal_stiffness = 0.0;      // k_n, N/m (applied to the length A0/(a_i+a_j))
  double tangential_stiffness = 0.0;  // k_t, N/m
  double normal_damping = 0.0;        // b_n, N s/m
  double tangential_damping = 0.0;    // b_t, N s/m
  double friction = 0.0;              // mu
  double contact_length_sum = 0.0;    // a_i + a_j, m
  double effective_mass = 0.0;        // m_i m_j / (m_i + m_j), kg
  double damping_ratio = 0.0;         // zeta
  bool clamp_tensile_normal_force = true;
};

PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j,
                                    const ContactRules& rules);

}  // namespace kerf
