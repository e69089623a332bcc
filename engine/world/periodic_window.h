// An optional periodic window in x: positions wrap into [x_lo, x_lo + length) and pairs
// interact through their nearest images (the minimum-image rule).
#pragma once

#include <cmath>

namespace kerf {

struct PeriodicWindow {
  double x_lo = 0.0;
  double length = 0.0;  // 0: not periodic

  bool periodic() const { return length > 0.0; }
  // The image of dx (a separation in x) nearest to zero.
  double minimum_image(double dx) const { return dx - length * std::nearbyint(dx / length); }
  // x moved into the window.
  double wrap(double x) const {
    const double shifted = x - x_lo;
    const double w = x_lo + (shifted - length * std::floor(shifted / length));
    return w < x_lo + length ? w : x_lo;  // a tiny negative shift can round up to the end
  }
};

}  // namespace kerf
