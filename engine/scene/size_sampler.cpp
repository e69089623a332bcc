#include "scene/size_sampler.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scene/standard_normal.h"
#include "scene/unit_uniform.h"

namespace kerf {
namespace {

constexpr double kMetresPerMicrometre = 1e-6;

}  // namespace

double draw_size_m(const LognormalSize& size, std::mt19937_64& rng) {
  const double z = standard_normal_quantile(uniform_open01(rng));
  return std::exp(size.mu + size.sigma * z) * kMetresPerMicrometre;
}

std::vector<double> draw_sizes_m(const LognormalSize& size, int count, std::mt19937_64& rng) {
  if (count < 0) {
    throw std::invalid_argument("grain count = " + std::to_string(count) + " must be 0 or more");
  }
  const LognormalSize checked = lognormal_size(size.mu, size.sigma);
  std::vector<double> sizes;
  sizes.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) sizes.push_back(draw_size_m(checked, rng));
  return sizes;
}

}  // namespace kerf
