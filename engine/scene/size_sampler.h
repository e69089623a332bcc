// Grain sizes drawn from a lognormal size distribution (physics.md section 5).
//
// By inversion, d = exp(mu + sigma * z(u)) with u uniform in (0, 1) from unit_uniform.h and
// z the standard normal quantile of standard_normal.h: one engine output per grain, and the
// same sizes for a seed with every standard library (std::lognormal_distribution is
// implementation-defined). Inversion is also monotone: a larger u is always a larger grain.
#pragma once

#include <random>
#include <vector>

#include "scene/grit.h"

namespace kerf {

// One size in metres (the distribution is in micrometres).
double draw_size_m(const LognormalSize& size, std::mt19937_64& rng);

// `count` sizes in metres, in draw order. Throws std::invalid_argument for count < 0 or a
// distribution that lognormal_size() would refuse.
std::vector<double> draw_sizes_m(const LognormalSize& size, int count, std::mt19937_64& rng);

}  // namespace kerf
