#include "measure/roughness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {
namespace {

constexpr double kNoSurface = -std::numeric_limits<double>::infinity();

// The highest point of the convex polygon on the vertical line at x, or kNoSurface if the
// line misses it. The line crosses the boundary at two points (or along a vertical edge);
// the top is the largest y over the edges whose x-span holds x.
double polygon_top_at(const ConvexPolygon& polygon, double x) {
  double top = kNoSurface;
  const int n = polygon.size();
  for (int i = 0; i < n; ++i) {
    const Vec2 a = polygon[i];
    const Vec2 b = polygon[(i + 1) % n];
    if (x < std::min(a.x, b.x) || x > std::max(a.x, b.x)) continue;
    const double y = (a.x == b.x) ? std::max(a.y, b.y)
                                  : a.y + (x - a.x) * ((b.y - a.y) / (b.x - a.x));
    top = std::max(top, y);
  }
  return top;
}

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + " = " + format_number(value) +
                                " must be finite");
  }
}

}  // namespace

int default_profile_samples(double length) {
  if (!std::isfinite(length) || length <= 0.0) {
    throw std::invalid_argument("profile length = " + format_number(length) +
                                " m must be finite and positive");
  }
  const double wanted = std::max<double>(kMinProfileSamples,
                                         std::ceil(length / kDefaultProfileSpacing));
  if (wanted > kMaxProfileSamples) {
    throw std::invalid_argument("profile length = " + format_number(length) +
                                " m needs more than " + std::to_string(kMaxProfileSamples) +
                                " samples at 0.1 um");
  }
  const int n = static_cast<int>(wanted);
  return (n + 4) / 5 * 5;
}

SurfaceProfile surface_profile(std::span<const ConvexPolygon> polygons,
                               const PeriodicWindow& window, double base_y, int samples) {
  if (!window.periodic() || !std::isfinite(window.length) || !std::isfinite(window.x_lo)) {
    throw std::invalid_argument("surface_profile: window (x_lo = " + format_number(window.x_lo) +
                                " m, length = " + format_number(window.length) +
                                " m) must be periodic with a finite, positive length");
  }
  if (samples < 5 || samples > kMaxProfileSamples) {
    throw std::invalid_argument("surface_profile: samples = " + std::to_string(samples) +
                                " must be in [5, " + std::to_string(kMaxProfileSamples) + "]");
  }
  require_finite(base_y, "surface_profile: base_y");

  SurfaceProfile profile;
  profile.x0 = window.x_lo;
  profile.length = window.length;
  profile.y.assign(static_cast<size_t>(samples), kNoSurface);
  const double length = window.length;
  const double h = profile.spacing();

  for (size_t p = 0; p < polygons.size(); ++p) {
    const ConvexPolygon& polygon = polygons[p];
    for (const Vec2 v : polygon) {
      if (!is_finite(v)) {
        throw std::invalid_argument("surface_profile: polygon " + std::to_string(p) +
                                    " has a vertex that is not finite");
      }
    }
    if (polygon.size() == 0) continue;
    const Aabb box = bounding_box(polygon.vertices());
    // Images x + m L that can reach into [x0, x0 + L).
    const int m_first = static_cast<int>(std::floor((window.x_lo - box.hi.x) / length));
    const int m_last = static_cast<int>(std::ceil((window.x_lo + length - box.lo.x) / length));
    for (int m = m_first; m <= m_last; ++m) {
      const double shift = m * length;
      // Candidate samples with a margin of one each side; the test against the box below,
      // with the same x as polygon_top_at sees, decides.
      const double i_lo = std::floor((box.lo.x + shift - window.x_lo) / h - 0.5) - 1.0;
      const double i_hi = std::ceil((box.hi.x + shift - window.x_lo) / h - 0.5) + 1.0;
      const int first = static_cast<int>(std::max(0.0, i_lo));
      const int last = static_cast<int>(std::min<double>(samples - 1, i_hi));
      for (int i = first; i <= last; ++i) {
        const double x = profile.x(i) - shift;  // the sample in the polygon's own frame
        if (x < box.lo.x || x > box.hi.x) continue;
        double& y = profile.y[static_cast<size_t>(i)];
        y = std::max(y, polygon_top_at(polygon, x));
      }
    }
  }
  for (double& y : profile.y) {
    if (y == kNoSurface) {
      y = base_y;
      ++profile.uncovered;
    }
  }
  return profile;
}

SurfaceProfile surface_profile(std::span<const ConvexPolygon> polygons,
                               const PeriodicWindow& window, double base_y) {
  return surface_profile(polygons, window, base_y, default_profile_samples(window.length));
}

std::array<double, 5> sampling_length_peak_to_valley(std::span<const double> profile) {
  const size_t n = profile.size();
  if (n < 5) {
    throw std::invalid_argument("roughness: a profile of " + std::to_string(n) +
                                " samples cannot be split into five sampling lengths");
  }
  std::array<double, 5> rt{};
  for (size_t j = 0; j < 5; ++j) {
    // Samples i with floor(5 i / n) == j.
    const size_t begin = (j * n + 4) / 5;
    const size_t end = ((j + 1) * n + 4) / 5;
    const auto [lo, hi] = std::minmax_element(profile.begin() + static_cast<long>(begin),
                                              profile.begin() + static_cast<long>(end));
    rt[j] = *hi - *lo;
  }
  return rt;
}

double roughness_rz(std::span<const double> profile) {
  const std::array<double, 5> rt = sampling_length_peak_to_valley(profile);
  return (rt[0] + rt[1] + rt[2] + rt[3] + rt[4]) / 5.0;
}

double mean_surface_position(const SurfaceProfile& profile) {
  if (profile.y.empty()) throw std::invalid_argument("mean_surface_position: empty profile");
  double sum = 0.0;
  for (double y : profile.y) sum += y;
  return sum / static_cast<double>(profile.y.size());
}

double mean_surface_position_from_area(std::span<const ConvexPolygon> polygons, double length,
                                       double base_y) {
  if (!std::isfinite(length) || length <= 0.0) {
    throw std::invalid_argument("mean_surface_position_from_area: length = " +
                                format_number(length) + " m must be finite and positive");
  }
  require_finite(base_y, "mean_surface_position_from_area: base_y");
  double area = 0.0;
  for (const ConvexPolygon& polygon : polygons) area += signed_area(polygon.vertices());
  return base_y + area / length;
}

}  // namespace kerf
