#include "scene/size_sampler.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scene/standard_normal.h"
#include "scene/unit_uniform.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

constexpr double kMetresPerMicrometre = 1e-6;

}  // namespace

void validate_size_range(const LognormalSize& size, const SizeRange& r) {
  if (!(std::isfinite(r.min_um) && r.min_um >= 0.0)) {
    throw std::invalid_argument("smallest grain size = " + format_number(r.min_um) +
                                " um is out of range; allowed [0, inf) um");
  }
  if (!(r.max_um > r.min_um)) {
    throw std::invalid_argument("largest grain size = " + format_number(r.max_um) +
                                " um is out of range; allowed (" + format_number(r.min_um) +
                                ", inf] um (above the smallest)");
  }
  if (!(lognormal_cdf(size, r.max_um) - lognormal_cdf(size, r.min_um) > 1e-12)) {
    throw std::invalid_argument("grain size range [" + format_number(r.min_um) + ", " + format_number(r.max_um) +
                                "] um holds none of the distribution (median " + format_number(std::exp(size.mu)) +
                                " um)");
  }
}

double draw_size_m(const LognormalSize& size, std::mt19937_64& rng, const SizeRange& range) {
  double u = uniform_open01(rng);
  if (range.min_um > 0.0 || std::isfinite(range.max_um)) {
    const double lo = lognormal_cdf(size, range.min_um);
    const double hi = std::isfinite(range.max_um) ? lognormal_cdf(size, range.max_um) : 1.0;
    u = lo + u * (hi - lo);
  }
  const double z = standard_normal_quantile(u);
  return std::exp(size.mu + size.sigma * z) * kMetresPerMicrometre;
}

std::vector<double> draw_sizes_m(const LognormalSize& size, int count, std::mt19937_64& rng,
                                 const SizeRange& range) {
  if (count < 0) {
    throw std::invalid_argument("grain count = " + std::to_string(count) + " must be 0 or more");
  }
  const LognormalSize checked = lognormal_size(size.mu, size.sigma);
  validate_size_range(checked, range);
  std::vector<double> sizes;
  sizes.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) sizes.push_back(draw_size_m(checked, rng, range));
  return sizes;
}

}  // namespace kerf
