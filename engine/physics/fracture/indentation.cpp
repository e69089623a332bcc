#include "physics/fracture/indentation.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

namespace {

enum class Bound { kOpen, kClosed };

void require(const char* field, double value, double lo, Bound lo_bound, double hi, Bound hi_bound,
             const char* range_text) {
  const bool above = lo_bound == Bound::kOpen ? value > lo : value >= lo;
  const bool below = hi_bound == Bound::kOpen ? value < hi : value <= hi;
  if (std::isfinite(value) && above && below) return;
  std::ostringstream s;
  s << "indentation parameters: " << field << " = " << format_number(value)
    << " is out of range; allowed " << range_text;
  throw std::invalid_argument(s.str());
}

void require_force(const char* function, double normal_force) {
  if (std::isfinite(normal_force) && normal_force >= 0.0) return;
  throw std::invalid_argument(std::string(function) + ": normal_force = " + format_number(normal_force) +
                              " N is out of range; allowed [0, inf) N");
}

}  // namespace

void validate_indentation_parameters(const IndentationParameters& p) {
  constexpr double inf = INFINITY;
  require("beta_n_um", p.beta_n_um, 0.0, Bound::kOpen, inf, Bound::kOpen, "(0, inf) um/N^n_n");
  // Crack length grows with force, and no indentation law has it grow faster than FN^2.
  require("n_n", p.n_n, 0.0, Bound::kOpen, 2.0, Bound::kClosed, "(0, 2]");
  require("beta_si", p.beta_si, 0.0, Bound::kOpen, inf, Bound::kOpen, "(0, inf)");
  require("alpha", p.alpha, 0.0, Bound::kOpen, inf, Bound::kOpen, "(0, inf)");
  require("psi_deg", p.psi_deg, 0.0, Bound::kOpen, 90.0, Bound::kOpen, "(0, 90) degrees");
  require("vickers_hardness", p.vickers_hardness, 0.0, Bound::kOpen, inf, Bound::kOpen, "(0, inf) Pa");
  require("eps", p.eps, 0.0, Bound::kOpen, inf, Bound::kOpen, "(0, inf)");
  require("fracture_toughness", p.fracture_toughness, 0.0, Bound::kOpen, inf, Bound::kOpen,
          "(0, inf) Pa sqrt(m)");
  require("critical_force", p.critical_force, 0.0, Bound::kClosed, inf, Bound::kOpen, "[0, inf) N");
  if (p.lc_meaning != LateralLengthMeaning::kHalfLength && p.lc_meaning != LateralLengthMeaning::kFullLength) {
    throw std::invalid_argument("indentation parameters: lc_meaning = " +
                                std::to_string(static_cast<int>(p.lc_meaning)) +
                                " is out of range; allowed kHalfLength or kFullLength");
  }
}

IndentationParameters indentation_parameters_for(const Material& surface) {
  validate_material(surface);
  IndentationParameters p;
  p.fracture_toughness = surface.fracture_toughness;
  p.critical_force = surface.critical_force;
  p.vickers_hardness = surface.vickers_hardness;
  try {
    validate_indentation_parameters(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("material '" + surface.name + "' cannot be the fracturing surface: " + e.what());
  }
  return p;
}

double lateral_crack_length(double normal_force, const IndentationParameters& p) {
  require_force("lateral_crack_length", normal_force);
  validate_indentation_parameters(p);
  // beta_n is in um per N^n_n: lc / um = beta_n * (FN / N)^n_n.
  return p.beta_n_um * 1e-6 * std::pow(normal_force, p.n_n);
}

double lateral_crack_depth(double normal_force, const IndentationParameters& p) {
  require_force("lateral_crack_depth", normal_force);
  validate_indentation_parameters(p);
  // pi sqrt(2) / cot(psi) = pi sqrt(2) tan(psi).
  const double psi = p.psi_deg * std::numbers::pi / 180.0;
  const double shape = std::cbrt(1.0 / (std::numbers::pi * std::numbers::sqrt2 * std::tan(psi)));
  return p.beta_si * shape * std::sqrt(p.alpha * normal_force / p.vickers_hardness) / 2.0;
}

double median_crack_depth(double normal_force, const IndentationParameters& p) {
  require_force("median_crack_depth", normal_force);
  validate_indentation_parameters(p);
  // K_Ic = FN / (beta0 c^(3/2)) solved for c, with eps = 1 / beta0.
  return std::pow(p.eps * normal_force / p.fracture_toughness, 2.0 / 3.0);
}

double fragment_half_length(double normal_force, const IndentationParameters& p) {
  const double lc = lateral_crack_length(normal_force, p);
  return p.lc_meaning == LateralLengthMeaning::kHalfLength ? lc : 0.5 * lc;
}

IndentationCracks indentation_cracks(double normal_force, const IndentationParameters& p) {
  IndentationCracks c;
  c.normal_force = normal_force;
  c.lateral_length = lateral_crack_length(normal_force, p);
  c.lateral_depth = lateral_crack_depth(normal_force, p);
  c.median_depth = median_crack_depth(normal_force, p);
  c.fragment_half_length = fragment_half_length(normal_force, p);
  c.above_critical = normal_force > p.critical_force;
  return c;
}

}  // namespace kerf
