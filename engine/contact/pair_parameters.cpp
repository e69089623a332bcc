#include "contact/pair_parameters.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "util/format.h"

namespace kerf {

namespace {

[[noreturn]] void out_of_range(const char* field, double value, const char* range) {
  std::ostringstream s;
  s << "contact." << field << " = " << format_number(value) << " is out of range; allowed " << range;
  throw std::invalid_argument(s.str());
}

double combine(PairStiffnessRule rule, double ki, double kj) {
  switch (rule) {
    case PairStiffnessRule::kSeries: return ki + kj > 0.0 ? ki * kj / (ki + kj) : 0.0;
    case PairStiffnessRule::kArithmeticMean: return 0.5 * (ki + kj);
  }
  return 0.0;
}

double reduced_mass(double mi, double mj) {
  if (std::isinf(mi)) return mj;
  if (std::isinf(mj)) return mi;
  return mi * mj / (mi + mj);
}

}  // namespace

void validate_contact_rules(const ContactRules& r) {
  if (!(std::isfinite(r.stiffness_size_fraction) && r.stiffness_size_fraction > 0.0)) {
    out_of_range("stiffness_size_fraction", r.stiffness_size_fraction, "(0, inf)");
  }
  if (!(std::isfinite(r.damping_ratio) && r.damping_ratio >= 0.0 && r.damping_ratio < 1.0)) {
    out_of_range("damping_ratio", r.damping_ratio,
                 "[0, 1) (0: use normal_restitution; >= 1 is over-damped)");
  }
  if (r.damping_ratio == 0.0 &&
      !(std::isfinite(r.normal_restitution) && r.normal_restitution > 0.0 &&
        r.normal_restitution <= 1.0)) {
    out_of_range("normal_restitution", r.normal_restitution, "(0, 1] (0 would be over-damped)");
  }
  if (!(std::isfinite(r.tangential_damping_factor) && r.tangential_damping_factor >= 0.0)) {
    out_of_range("tangential_damping_factor", r.tangential_damping_factor, "[0, inf)");
  }
}

double damping_ratio_for_restitution(double e) {
  const double l = std::log(e);
  if (l == 0.0) return 0.0;  // e = 1: no damping (and not -0)
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double restitution_for_damping_ratio(double zeta) {
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j,
                                    const ContactRules& rules) {
  const Material& mi = *i.material;
  const Material& mj = *j.material;
  const double f = rules.stiffness_size_fraction;
  const double kni = mi.youngs_modulus * i.stiffness_size * f;
  const double knj = mj.youngs_modulus * j.stiffness_size * f;
  const double kti = kni / (2.0 * (1.0 + mi.poisson_ratio));
  const double ktj = knj / (2.0 * (1.0 + mj.poisson_ratio));

  PairParameters p;
  p.normal_stiffness = combine(rules.stiffness_rule, kni, knj);
  p.tangential_stiffness = combine(rules.stiffness_rule, kti, ktj);
  p.friction = rules.friction_rule == PairFrictionRule::kMinimum
                   ? std::min(mi.friction, mj.friction)
                   : 0.5 * (mi.friction + mj.friction);
  p.contact_length_sum = i.contact_length + j.contact_length;
  p.effective_mass = reduced_mass(i.mass, j.mass);
  p.damping_ratio = rules.damping_ratio > 0.0 ? rules.damping_ratio
                                              : damping_ratio_for_restitution(rules.normal_restitution);
  p.clamp_tensile_normal_force = rules.clamp_tensile_normal_force;
  // Two immovable bodies never need damping (and an infinite mass would make it infinite).
  if (std::isfinite(p.effective_mass)) {
    p.normal_damping = 2.0 * p.damping_ratio * std::sqrt(p.effective_mass * p.normal_stiffness);
    p.tangential_damping = 2.0 * p.damping_ratio * rules.tangential_damping_factor *
                           std::sqrt(p.effective_mass * p.tangential_stiffness);
  }
  return p;
}

}  // namespace kerf
