#include "contact/pair_parameters.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "contact/restitution.h"
#include "kerf/util/format.h"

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

double minimum_clamped_restitution() {
  // A flat face's floor (a corner's is lower), rounded up to three digits.
  return std::ceil(lowest_reachable_restitution(1.0, true) * 1000.0) / 1000.0;
}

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
  if (r.damping_ratio == 0.0 && r.damping_sizing == DampingSizing::kContactStiffness &&
      r.clamp_tensile_normal_force) {
    const double lowest = minimum_clamped_restitution();
    if (r.normal_restitution < lowest) {
      out_of_range("normal_restitution", r.normal_restitution,
                   ("[" + format_number(lowest) + ", 1] (a clamped dashpot lets a flat face go before it rebounds "
                                                  "slower, however damped)").c_str());
    }
  }
  if (!(std::isfinite(r.tangential_damping_factor) && r.tangential_damping_factor >= 0.0)) {
    out_of_range("tangential_damping_factor", r.tangential_damping_factor, "[0, inf)");
  }
  if (r.damping_sizing != DampingSizing::kContactStiffness && r.damping_sizing != DampingSizing::kNormalStiffness) {
    out_of_range("damping_sizing", static_cast<double>(r.damping_sizing), "kContactStiffness or kNormalStiffness");
  }
  if (r.surface_law != SurfaceLaw::kPlastic && r.surface_law != SurfaceLaw::kArea) {
    out_of_range("surface_law", static_cast<double>(r.surface_law), "kPlastic or kArea");
  }
}

ContactModel make_contact_model(const ContactRules& rules) {
  validate_contact_rules(rules);
  ContactModel m{rules, 0.0, 0.0};
  if (rules.damping_ratio > 0.0) {
    m.damping_ratio_flat = m.damping_ratio_corner = rules.damping_ratio;
  } else if (rules.damping_sizing == DampingSizing::kNormalStiffness) {
    m.damping_ratio_flat = m.damping_ratio_corner = damping_ratio_for_restitution(rules.normal_restitution);
  } else {
    const bool clamp = rules.clamp_tensile_normal_force;
    m.damping_ratio_flat = damping_ratio_for_power_law(rules.normal_restitution, 1.0, clamp);
    m.damping_ratio_corner = damping_ratio_for_power_law(rules.normal_restitution, 2.0, clamp);
  }
  return m;
}

double damping_ratio_for_restitution(double e) {
  const double l = std::log(e);
  if (l == 0.0) return 0.0;  // e = 1: no damping (and not -0)
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double restitution_for_damping_ratio(double zeta) {
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

namespace {

// The plane-strain modulus of a pair: E* = 1 / ((1 - nu_i^2) / Y_i + (1 - nu_j^2) / Y_j).
double plane_strain_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// The hardness at which the pair yields: the softer of the materials that have one (0: none).
double yield_hardness(const Material& a, const Material& b) {
  if (a.vickers_hardness > 0.0 && b.vickers_hardness > 0.0) return std::min(a.vickers_hardness, b.vickers_hardness);
  return std::max(a.vickers_hardness, b.vickers_hardness);
}

}  // namespace

PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j, const ContactModel& model) {
  const ContactRules& rules = model.rules;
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
  p.damping_ratio = model.damping_ratio_flat;
  p.damping_ratio_corner = model.damping_ratio_corner;
  p.damping_sizing = rules.damping_ratio > 0.0 ? DampingSizing::kNormalStiffness : rules.damping_sizing;
  p.clamp_tensile_normal_force = rules.clamp_tensile_normal_force;
  const double hardness = yield_hardness(mi, mj);
  const double depth = i.depth > 0.0 && j.depth > 0.0 ? std::min(i.depth, j.depth) : std::max(i.depth, j.depth);
  if (rules.surface_law == SurfaceLaw::kPlastic && hardness > 0.0 && depth > 0.0) {
    p.law = NormalLaw::kPlastic;
    p.yield_force_per_chord = hardness * depth;
    p.elastic_stiffness = plane_strain_modulus(mi, mj) * depth;
    // The tangential spring keeps the pair rule's ratio to the normal one: against the stiff
    // elastic branch, the area law's k_t would be too soft to hold a sticking contact within
    // the short contacts the hardness makes.
    p.tangential_stiffness *= p.elastic_stiffness / p.normal_stiffness;
  }
  // Two immovable bodies never need damping (and an infinite mass would make it infinite).
  if (std::isfinite(p.effective_mass)) {
    p.normal_damping = 2.0 * p.damping_ratio * std::sqrt(p.effective_mass * p.normal_stiffness);
    // The tangential spring is linear and never clamped: the linear law's zeta.
    const double zeta_t = rules.damping_ratio > 0.0 ? rules.damping_ratio
                                                    : damping_ratio_for_restitution(rules.normal_restitution);
    p.tangential_damping = 2.0 * zeta_t * rules.tangential_damping_factor *
                           std::sqrt(p.effective_mass * p.tangential_stiffness);
    if (p.contact_length_sum > 0.0) {
      p.damping_scale = 2.0 * std::sqrt(p.effective_mass * p.normal_stiffness / p.contact_length_sum);
    }
    p.elastic_damping = 2.0 * p.damping_ratio * std::sqrt(p.effective_mass * p.elastic_stiffness);
  }
  return p;
}

PairParameters make_pair_parameters(const ContactSide& i, const ContactSide& j, const ContactRules& rules) {
  return make_pair_parameters(i, j, make_contact_model(rules));
}

}  // namespace kerf
