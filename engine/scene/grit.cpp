#include "scene/grit.h"

#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "scene/standard_normal.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

// FEPA 42-2:2006 microgrits, as quoted in Liedke & Kuna (2013), Table 1. The ds50 tolerance of
// +-1.0 um belongs to the standard's acceptance test, not to the distribution, and is not kept.
constexpr std::array<Grit, 4> kFepaGrits{{
    {"F400", {32.0, 17.3, 8.0}},
    {"F500", {25.0, 12.8, 5.0}},
    {"F600", {19.0, 9.3, 3.0}},
    {"F800", {14.0, 6.5, 2.0}},
}};

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

void require_positive_size(std::string_view field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string(field) + " = " + format_number(value) +
                                " is not allowed; a grit size must be a positive finite number of um");
  }
}

}  // namespace

std::span<const Grit> fepa_grits() { return kFepaGrits; }

std::optional<Grit> find_grit(std::string_view name) {
  for (const Grit& g : kFepaGrits) {
    if (equal_ignoring_case(g.name, name)) return g;
  }
  return std::nullopt;
}

std::string known_grit_names() {
  std::string names;
  for (const Grit& g : kFepaGrits) {
    if (!names.empty()) names += ", ";
    names += g.name;
  }
  return names;
}

Grit require_grit(std::string_view name) {
  if (std::optional<Grit> g = find_grit(name)) return *g;
  throw std::invalid_argument("unknown grit '" + std::string(name) + "'; known grits: " +
                              known_grit_names() + " (or give ds3_um, ds50_um, ds94_um, or mu and sigma)");
}

void validate_grit_sizes(const GritSizes& s) {
  require_positive_size("ds3_um", s.ds3_um);
  require_positive_size("ds50_um", s.ds50_um);
  require_positive_size("ds94_um", s.ds94_um);
  if (!(s.ds3_um > s.ds50_um)) {
    throw std::invalid_argument("ds3_um = " + format_number(s.ds3_um) + " must be greater than ds50_um = " +
                                format_number(s.ds50_um) + " (ds3 is the coarse tail: 3 % of grains are coarser)");
  }
  if (!(s.ds50_um > s.ds94_um)) {
    throw std::invalid_argument("ds94_um = " + format_number(s.ds94_um) + " must be less than ds50_um = " +
                                format_number(s.ds50_um) + " (ds94 is the fine tail: 94 % of grains are coarser)");
  }
}

LognormalSize fit_lognormal(const GritSizes& s) {
  validate_grit_sizes(s);
  const double mu = std::log(s.ds50_um);
  const double z3 = standard_normal_quantile(kDs3CumulativeFraction);
  const double z94 = standard_normal_quantile(kDs94CumulativeFraction);
  // Least squares of sigma alone (mu fixed) over the two tail points. Both terms are
  // positive (z3 > 0 with ds3 > ds50, z94 < 0 with ds94 < ds50), so sigma > 0.
  const double sigma = (z3 * (std::log(s.ds3_um) - mu) + z94 * (std::log(s.ds94_um) - mu)) /
                       (z3 * z3 + z94 * z94);
  return {mu, sigma};
}

LognormalSize fit_lognormal(double ds3_um, double ds50_um, double ds94_um) {
  return fit_lognormal(GritSizes{ds3_um, ds50_um, ds94_um});
}

LognormalSize lognormal_size(double mu, double sigma) {
  if (!std::isfinite(mu)) {
    throw std::invalid_argument("mu = " + format_number(mu) +
                                " is not allowed; mu (mean of ln(d / 1 um)) must be a finite number");
  }
  if (!(std::isfinite(sigma) && sigma > 0.0)) {
    throw std::invalid_argument("sigma = " + format_number(sigma) +
                                " is not allowed; sigma (standard deviation of ln(d / 1 um)) must be "
                                "positive and finite");
  }
  return {mu, sigma};
}

double lognormal_cdf(const LognormalSize& size, double d_um) {
  if (!(d_um > 0.0)) return 0.0;
  return standard_normal_cdf((std::log(d_um) - size.mu) / size.sigma);
}

}  // namespace kerf
