// The surface profile, its roughness Rz and the mean surface position (docs/model.md section 7).
//
// Profile: the upper envelope y_top(x) of the surface polygons over the periodic window
// [x0, x0 + L): at each sampling point, the highest point of any polygon (or of any periodic
// image of it, shifted by a multiple of L) on the vertical line there. Voids under an overhang
// do not show: a stylus sees the top only.
// Sampling: N points at the cell midpoints x_i = x0 + (i + 1/2) L / N, so that the mean of the
// samples is the midpoint rule for (1/L) integral y_top dx. By default N is the larger of 4096
// and L / 0.1 um (5000 for the 500 um window), rounded up to a multiple of 5 so that the five
// sampling lengths of Rz hold equal numbers of samples. 0.1 um resolves a fragment at F_crit
// (2 lc ~ 1.4 um wide, hc ~ 2 um deep) with ~14 samples.
// A sampling point that no polygon covers (a hole through the layer) is given base_y and
// counted in SurfaceProfile::uncovered.
//
// Rz = (1/5) sum_{i=1..5} Rt_i, Rt_i = max - min of the profile within the i-th of five
// consecutive sampling lengths of L / 5 each, starting at x0. No form removal or filtering
// (the nominal surface is flat and horizontal; ISO 4287's lambda_c filter is not applied), so
// Rz is invariant to adding a constant to the profile but not to tilting it. The sampling
// lengths start at x0: a periodic surface gives a slightly different Rz for another origin.
//
// Mean surface position, two ways:
//   - mean_surface_position(profile): the mean of y_top. What a profilometer would report, and
//     consistent with Rz; it carries the sampling error of the midpoint rule and counts the
//     void under an overhang as material.
//   - mean_surface_position_from_area(polygons, L, base_y) = base_y + (total polygon area) / L.
//     Exact (no sampling), O(polygons), and it moves by exactly (area removed) / L at each
//     removal event, so that rr * L * D is the removed volume per unit time: the quantity the
//     Preston law is about. It assumes the polygons tile the layer above a flat bottom at
//     base_y without overlaps, and that each polygon is listed once (not with its images).
//   The removal rate should be measured with the area form (volume conservation, no
//   resolution dependence, cheap enough for every sample); the profile mean is the check and
//   the two agree to the sampling error when there are no overhangs.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "world/periodic_window.h"

namespace kerf {

inline constexpr double kDefaultProfileSpacing = 0.1e-6;  // m
inline constexpr int kMinProfileSamples = 4096;
inline constexpr int kMaxProfileSamples = 1 << 26;

struct SurfaceProfile {
  double x0 = 0.0;      // m, start of the window
  double length = 0.0;  // m, L
  std::vector<double> y;  // m, y[i] = y_top(x0 + (i + 1/2) * spacing())
  int uncovered = 0;    // samples that no polygon covers (set to base_y)

  int size() const { return static_cast<int>(y.size()); }
  double spacing() const { return length / static_cast<double>(y.size()); }
  double x(int i) const { return x0 + (i + 0.5) * spacing(); }
};

// max(4096, ceil(L / 0.1 um)) rounded up to a multiple of 5. Throws std::invalid_argument for
// a length that is not finite and positive, or that would need more than 2^26 samples.
int default_profile_samples(double length);

// The upper envelope over `window` (which must be periodic: length > 0) at `samples` points
// (>= 5). Throws std::invalid_argument for a non-periodic window, samples < 5 or
// > kMaxProfileSamples, a base_y that is not finite, or a polygon with a non-finite vertex.
SurfaceProfile surface_profile(std::span<const ConvexPolygon> polygons,
                               const PeriodicWindow& window, double base_y, int samples);
// With default_profile_samples(window.length).
SurfaceProfile surface_profile(std::span<const ConvexPolygon> polygons,
                               const PeriodicWindow& window, double base_y);

// Rt_i, peak to valley, in each of five consecutive sampling lengths: sample i belongs to
// length floor(5 i / N). Throws std::invalid_argument for fewer than 5 samples.
std::array<double, 5> sampling_length_peak_to_valley(std::span<const double> profile);
// Rz = mean of the five Rt_i.
double roughness_rz(std::span<const double> profile);
inline double roughness_rz(const SurfaceProfile& p) { return roughness_rz(p.y); }

// Mean of the profile, m. Throws std::invalid_argument for an empty profile.
double mean_surface_position(const SurfaceProfile& profile);
// base_y + sum of polygon areas / length, m. Throws std::invalid_argument for a length that
// is not finite and positive, or a base_y that is not finite.
double mean_surface_position_from_area(std::span<const ConvexPolygon> polygons, double length,
                                       double base_y);

}  // namespace kerf
