// Grain sizes drawn from a lognormal size distribution (docs/model.md section 5), optionally
// truncated to a range: the fine tail sets the time step and the coarse tail carries the wire,
// so grains outside the grit's physical range would decide a run (model 3 truncates to the
// grit's ds94 / 2 .. 1.3 ds3).
//
// By inversion, d = exp(mu + sigma * z(u)) with u uniform in (0, 1) from unit_uniform.h and
// z the standard normal quantile of standard_normal.h: one engine output per grain, and the
// same sizes for a seed with every standard library (std::lognormal_distribution is
// implementation-defined). Inversion is also monotone: a larger u is always a larger grain.
// Truncated to [min, max], u is mapped onto (F(min), F(max)) first (F the lognormal's CDF), so
// the truncated distribution is drawn exactly, one engine output per grain; untruncated, that
// map is the identity to the bit.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "scene/grit.h"

namespace kerf {

// The range sizes are drawn from, um: [0, inf) is the whole distribution.
struct SizeRange {
  double min_um = 0.0;
  double max_um = INFINITY;
};

// Throws std::invalid_argument naming the bound unless 0 <= min < max (max may be infinite)
// and the range holds some of the distribution's probability.
void validate_size_range(const LognormalSize& size, const SizeRange& range);

// One size in metres (the distribution is in micrometres).
double draw_size_m(const LognormalSize& size, std::mt19937_64& rng, const SizeRange& range = {});

// `count` sizes in metres, in draw order. Throws std::invalid_argument for count < 0, a
// distribution that lognormal_size() would refuse or a range validate_size_range refuses.
std::vector<double> draw_sizes_m(const LognormalSize& size, int count, std::mt19937_64& rng,
                                 const SizeRange& range = {});

}  // namespace kerf
