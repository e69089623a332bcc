// The measures on a surface that a removal event has cut (physics/fracture/surface_cut.h): the
// area form of the mean surface position drops by exactly the removed area / L, the profile
// mean agrees with it to the sampling error, and Rz sees the notch.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "measure/roughness.h"
#include "physics/fracture/fragment.h"
#include "physics/fracture/surface_cut.h"

namespace kerf {
namespace {

constexpr double kUm = 1e-6;

TEST(SurfaceAfterCut, MeanPositionDropsByTheRemovedAreaOverL) {
  // A 500 um slab from -20 um to 0, in 50 columns of 10 um; a 1.4 um x 2 um fragment taken
  // out at x = 253 um (the notch inside one column), with a clearance above the surface.
  const PeriodicWindow window{0.0, 500 * kUm};
  const double base = -20 * kUm;
  std::vector<ConvexPolygon> surface;
  for (int i = 0; i < 50; ++i) {
    const Vec2 v[] = {{10 * i * kUm, base}, {10 * (i + 1) * kUm, base},
                      {10 * (i + 1) * kUm, 0.0}, {10 * i * kUm, 0.0}};
    surface.push_back(ConvexPolygon::validated(v, "column"));
  }
  const double before = mean_surface_position_from_area(surface, window.length, base);
  EXPECT_NEAR(before, 0.0, 1e-20);

  const Fragment fragment =
      rectangular_fragment({253 * kUm, 0.0}, {0.0, 1.0}, 0.7 * kUm, 2 * kUm, 1 * kUm);
  const SurfaceCut cut = cut_surface(surface, fragment);
  ASSERT_GT(cut.removed_area, 0.0);
  EXPECT_NEAR(cut.removed_area, 1.4 * kUm * 2 * kUm, 1e-6 * 2.8 * kUm * kUm);

  const double after = mean_surface_position_from_area(cut.surface, window.length, base);
  const double drop = cut.removed_area / window.length;
  EXPECT_NEAR(before - after, drop, 1e-9 * drop);

  // The profile at 0.1 um: the notch walls fall on arbitrary x, so the midpoint rule may
  // misplace up to a cell at each wall: |error| <= 2 * 2 um * 0.1 um / L.
  const SurfaceProfile profile = surface_profile(cut.surface, window, base);
  EXPECT_EQ(profile.uncovered, 0);
  EXPECT_NEAR(mean_surface_position(profile), after,
              2 * 2 * kUm * profile.spacing() / window.length);
  // Rz: the notch, 2 um deep, lies in the third sampling length; the others are flat.
  const std::array<double, 5> rt = sampling_length_peak_to_valley(profile.y);
  EXPECT_NEAR(rt[2], 2 * kUm, 1e-12);
  EXPECT_EQ(rt[0], 0.0);
  EXPECT_EQ(rt[4], 0.0);
  EXPECT_NEAR(roughness_rz(profile), 0.4 * kUm, 1e-12);
}

}  // namespace
}  // namespace kerf
