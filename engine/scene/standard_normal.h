// The standard normal distribution: its CDF and its quantile (inverse CDF).
//
// Written here rather than taken from <random> or a library so that grain sizes, which are
// drawn by inverting the CDF, are the same numbers with every standard library.
#pragma once

namespace kerf {

// Phi(z) = P(Z <= z), through std::erfc so that the lower tail keeps full relative precision.
double standard_normal_cdf(double z);

// z with Phi(z) = p, for 0 < p < 1; throws std::invalid_argument otherwise (an infinite
// quantile would silently become an infinite grain). Acklam's rational approximation
// (relative error 1.15e-9) refined by one Halley step on erfc, which brings it to ~1e-15.
// The upper half is the lower half reflected: quantile(p) == -quantile(1 - p) exactly for
// p > 0.5 (where 1 - p is exact).
double standard_normal_quantile(double p);

}  // namespace kerf
