// The surface profile, Rz and the mean surface position, on surfaces whose answers are known
// by hand: rows of rectangles, a sawtooth, a flat surface, an overhang.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "kerf/geometry/polygon.h"
#include "measure/roughness.h"

namespace kerf {
namespace {

constexpr double kUm = 1e-6;

ConvexPolygon rect(double x_lo, double x_hi, double y_lo, double y_hi) {
  const Vec2 v[] = {{x_lo, y_lo}, {x_hi, y_lo}, {x_hi, y_hi}, {x_lo, y_hi}};
  return ConvexPolygon::validated(v, "rect");
}

// Columns of the given widths and top heights over [x0, x0 + sum widths), bottom at base.
std::vector<ConvexPolygon> columns(double x0, double base, const std::vector<double>& widths,
                                   const std::vector<double>& tops) {
  std::vector<ConvexPolygon> out;
  double x = x0;
  for (size_t i = 0; i < widths.size(); ++i) {
    out.push_back(rect(x, x + widths[i], base, tops[i]));
    x += widths[i];
  }
  return out;
}

// A 10 um window, sampled every 0.01 um (1000 samples, 200 per sampling length): the column
// edges at whole micrometres fall halfway between samples.
const PeriodicWindow kWindow{0.0, 10 * kUm};
constexpr int kSamples = 1000;
constexpr double kBase = -10 * kUm;

// Each sampling length (2 um) holds two 1 um columns: Rt_i = |difference of their tops|.
//   tops (um):  3, 1 | 2, 2 | 5, 0.5 | 1, 4 | 2.5, 3
//   Rt_i (um):   2   |  0   |  4.5   |  3   |  0.5     -> Rz = 10 / 5 = 2 um.
const std::vector<double> kTops = {3 * kUm, 1 * kUm, 2 * kUm, 2 * kUm, 5 * kUm,
                                   0.5 * kUm, 1 * kUm, 4 * kUm, 2.5 * kUm, 3 * kUm};
const std::vector<double> kWidths(10, 1 * kUm);

TEST(Roughness, RzOfRectanglesMatchesTheHandValue) {
  const std::vector<ConvexPolygon> surface = columns(0.0, kBase, kWidths, kTops);
  const SurfaceProfile p = surface_profile(surface, kWindow, kBase, kSamples);
  EXPECT_EQ(p.uncovered, 0);
  const std::array<double, 5> rt = sampling_length_peak_to_valley(p.y);
  const double expected_rt[5] = {2 * kUm, 0.0, 4.5 * kUm, 3 * kUm, 0.5 * kUm};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(rt[i], expected_rt[i], 1e-18) << i;
  EXPECT_NEAR(roughness_rz(p), 2 * kUm, 1e-18);
}

TEST(Roughness, RzOfASawtoothMatchesTheHandValue) {
  // Teeth 1 um wide rising from 0 to H = 2 um (right trapezoids over a base at -5 um). The
  // samples sit 0.005 um in from each tooth's ends, so the sampled peak-to-valley in every
  // sampling length is H (1 - 0.01 um / 1 um) = 1.98 um, and Rz is the same.
  const double h_tooth = 2 * kUm;
  std::vector<ConvexPolygon> teeth;
  for (int i = 0; i < 10; ++i) {
    const double x = i * kUm;
    const Vec2 v[] = {{x, -5 * kUm}, {x + kUm, -5 * kUm}, {x + kUm, h_tooth}, {x, 0.0}};
    teeth.push_back(ConvexPolygon::validated(v, "tooth"));
  }
  const SurfaceProfile p = surface_profile(teeth, kWindow, -5 * kUm, kSamples);
  EXPECT_EQ(p.uncovered, 0);
  EXPECT_NEAR(roughness_rz(p), 1.98 * kUm, 1e-17);
  // The mean of a sawtooth is H / 2 (midpoint samples integrate a linear tooth exactly).
  EXPECT_NEAR(mean_surface_position(p), 1 * kUm, 1e-17);
  EXPECT_NEAR(mean_surface_position_from_area(teeth, kWindow.length, -5 * kUm), 1 * kUm, 1e-17);
}

TEST(Roughness, FlatSurfaceHasZeroRz) {
  // One slab, and the same surface cut into uneven pieces.
  const std::vector<ConvexPolygon> slab = {rect(0.0, 10 * kUm, kBase, 0.0)};
  const std::vector<ConvexPolygon> pieces =
      columns(0.0, kBase, {0.3 * kUm, 2.2 * kUm, 4 * kUm, 3.5 * kUm}, {0.0, 0.0, 0.0, 0.0});
  for (const auto* surface : {&slab, &pieces}) {
    const SurfaceProfile p = surface_profile(*surface, kWindow, kBase);
    EXPECT_EQ(p.uncovered, 0);
    EXPECT_EQ(roughness_rz(p), 0.0);
    EXPECT_EQ(mean_surface_position(p), 0.0);
  }
}

TEST(Roughness, RzIsInvariantToAConstantShift) {
  const double shift = 37 * kUm;  // the whole surface raised
  std::vector<double> shifted_tops;
  for (double t : kTops) shifted_tops.push_back(t + shift);
  const SurfaceProfile a =
      surface_profile(columns(0.0, kBase, kWidths, kTops), kWindow, kBase, kSamples);
  const SurfaceProfile b = surface_profile(columns(0.0, kBase + shift, kWidths, shifted_tops),
                                           kWindow, kBase + shift, kSamples);
  EXPECT_NEAR(roughness_rz(b), roughness_rz(a), 1e-18);
  EXPECT_NEAR(mean_surface_position(b), mean_surface_position(a) + shift, 1e-18);
  // Rz of the raw profile, shifted by a constant.
  std::vector<double> raw = a.y;
  for (double& y : raw) y -= 1e-3;
  EXPECT_NEAR(roughness_rz(raw), roughness_rz(a), 1e-15);
}

TEST(Roughness, PeriodicImagesGiveTheSameProfile) {
  // The same surface stored at x + L, or with its first column straddling the seam (moved
  // from [0, 1] um to [-0.5, 0.5] um, the rest moved along), seen through windows that start
  // at 0 and at -0.5 um.
  const SurfaceProfile base =
      surface_profile(columns(0.0, kBase, kWidths, kTops), kWindow, kBase, kSamples);
  const SurfaceProfile images = surface_profile(
      columns(kWindow.length, kBase, kWidths, kTops), kWindow, kBase, kSamples);
  ASSERT_EQ(images.uncovered, 0);
  for (int i = 0; i < kSamples; ++i) EXPECT_NEAR(images.y[i], base.y[i], 1e-18) << i;

  // Columns moved by -0.5 um: the first one now straddles x = 0; a window starting at
  // -0.5 um sees the same profile as before.
  const SurfaceProfile moved = surface_profile(columns(-0.5 * kUm, kBase, kWidths, kTops),
                                               PeriodicWindow{-0.5 * kUm, kWindow.length},
                                               kBase, kSamples);
  ASSERT_EQ(moved.uncovered, 0);
  for (int i = 0; i < kSamples; ++i) EXPECT_NEAR(moved.y[i], base.y[i], 1e-18) << i;
  // ... and a window starting at 0 sees it rotated by 50 samples, the last column wrapping.
  const SurfaceProfile rotated =
      surface_profile(columns(-0.5 * kUm, kBase, kWidths, kTops), kWindow, kBase, kSamples);
  ASSERT_EQ(rotated.uncovered, 0);
  for (int i = 0; i < kSamples; ++i) {
    EXPECT_NEAR(rotated.y[i], base.y[(i + 50) % kSamples], 1e-18) << i;
  }
}

TEST(MeanSurfacePosition, RowOfRectanglesOfKnownHeights) {
  // Widths 1..4 um (sum 10 um), tops 1, -2, 3, 0.5 um above a base at -10 um:
  // mean = (1*1 + 2*(-2) + 3*3 + 4*0.5) / 10 = 0.8 um.
  const std::vector<double> widths = {1 * kUm, 2 * kUm, 3 * kUm, 4 * kUm};
  const std::vector<double> tops = {1 * kUm, -2 * kUm, 3 * kUm, 0.5 * kUm};
  const std::vector<ConvexPolygon> surface = columns(0.0, kBase, widths, tops);
  const SurfaceProfile p = surface_profile(surface, kWindow, kBase, kSamples);
  EXPECT_NEAR(mean_surface_position(p), 0.8 * kUm, 1e-18);
  EXPECT_NEAR(mean_surface_position_from_area(surface, kWindow.length, kBase), 0.8 * kUm,
              1e-18);
  // With the default resolution (4096 -> 4100 samples of 2.44 nm), the column edges at 1, 3
  // and 6 um are no longer on cell boundaries: the midpoint rule misplaces at most one cell
  // per edge, an error of at most (sum of the steps, 3 + 5 + 2.5 um) * cell / L.
  const SurfaceProfile coarse = surface_profile(surface, kWindow, kBase);
  EXPECT_EQ(coarse.size(), 4100);
  EXPECT_NEAR(mean_surface_position(coarse), 0.8 * kUm, 10.5 * kUm / 4100);
}

TEST(MeanSurfacePosition, OverhangCountsDifferentlyInTheTwoForms) {
  // A slab to y = 0 and a block [4, 6] x [1, 2] um floating above it: the profile sees the
  // block's top over 2 um of the 10 (mean 2 * 2 / 10 = 0.4 um); the area counts only material
  // (mean 2 * 1 / 10 = 0.2 um). The gap of 1 um under the block is the difference.
  const std::vector<ConvexPolygon> surface = {rect(0.0, 10 * kUm, kBase, 0.0),
                                              rect(4 * kUm, 6 * kUm, 1 * kUm, 2 * kUm)};
  const SurfaceProfile p = surface_profile(surface, kWindow, kBase, kSamples);
  EXPECT_NEAR(mean_surface_position(p), 0.4 * kUm, 1e-18);
  EXPECT_NEAR(mean_surface_position_from_area(surface, kWindow.length, kBase), 0.2 * kUm,
              1e-18);
}

TEST(MeanSurfacePosition, AHoleThroughTheLayerDropsToTheBase) {
  // Columns over [0, 4] and [6, 10] um: the 2 um gap is 200 uncovered samples at base_y.
  const std::vector<ConvexPolygon> surface = {rect(0.0, 4 * kUm, kBase, 0.0),
                                              rect(6 * kUm, 10 * kUm, kBase, 0.0)};
  const SurfaceProfile p = surface_profile(surface, kWindow, kBase, kSamples);
  EXPECT_EQ(p.uncovered, 200);
  EXPECT_NEAR(mean_surface_position(p), 0.2 * kBase, 1e-18);
  EXPECT_NEAR(mean_surface_position_from_area(surface, kWindow.length, kBase), 0.2 * kBase,
              1e-18);
}

TEST(Roughness, DefaultSamplingAndBadInput) {
  EXPECT_EQ(default_profile_samples(500 * kUm), 5000);
  EXPECT_EQ(default_profile_samples(10 * kUm), 4100);
  EXPECT_EQ(default_profile_samples(1000.33 * kUm), 10005);  // ceil(10003.3), then x5
  EXPECT_THROW(default_profile_samples(0.0), std::invalid_argument);
  EXPECT_THROW(default_profile_samples(NAN), std::invalid_argument);
  const std::vector<ConvexPolygon> slab = {rect(0.0, 10 * kUm, kBase, 0.0)};
  EXPECT_THROW(surface_profile(slab, PeriodicWindow{0.0, 0.0}, kBase), std::invalid_argument);
  EXPECT_THROW(surface_profile(slab, kWindow, kBase, 4), std::invalid_argument);
  EXPECT_THROW(surface_profile(slab, kWindow, NAN, 100), std::invalid_argument);
  EXPECT_THROW(roughness_rz(std::vector<double>{1, 2, 3, 4}), std::invalid_argument);
  EXPECT_THROW(mean_surface_position_from_area(slab, -1.0, 0.0), std::invalid_argument);
}

TEST(Roughness, UnequalSamplingLengthsFollowTheFloorRule) {
  // 7 samples: lengths hold samples {0, 1}, {2}, {3, 4}, {5}, {6} (floor(5 i / 7)).
  const std::vector<double> y = {0.0, 1.0, 5.0, 2.0, 4.0, 9.0, 3.0};
  const std::array<double, 5> rt = sampling_length_peak_to_valley(y);
  EXPECT_EQ(rt[0], 1.0);
  EXPECT_EQ(rt[1], 0.0);
  EXPECT_EQ(rt[2], 2.0);
  EXPECT_EQ(rt[3], 0.0);
  EXPECT_EQ(rt[4], 0.0);
  EXPECT_DOUBLE_EQ(roughness_rz(y), 3.0 / 5.0);
}

}  // namespace
}  // namespace kerf
