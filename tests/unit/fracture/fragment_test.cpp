// The fragment of an event: the rectangle of fragment.h, in the frame of the contact point.
#include "physics/fracture/fragment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace kerf {
namespace {

TEST(Fragment, FlatSurfaceRectangle) {
  const Fragment f = rectangular_fragment({2e-4, -3e-6}, {0.0, 1.0}, 1e-6, 2e-6, 0.5e-6);
  EXPECT_EQ(f.origin, (Vec2{2e-4, -3e-6}));
  ASSERT_EQ(f.shape.size(), 4);
  // Bottom-left, bottom-right, top-right, top-left, relative to the contact point, exactly.
  EXPECT_EQ(f.shape[0], (Vec2{-1e-6, -2e-6}));
  EXPECT_EQ(f.shape[1], (Vec2{1e-6, -2e-6}));
  EXPECT_EQ(f.shape[2], (Vec2{1e-6, 0.5e-6}));
  EXPECT_EQ(f.shape[3], (Vec2{-1e-6, 0.5e-6}));
  EXPECT_EQ(convex_polygon_defect(f.world_polygon().vertices()), "");
  EXPECT_NEAR(signed_area(f.shape.vertices()), 2e-6 * 2.5e-6, 1e-24);
}

TEST(Fragment, TiltedNormalGivesARotatedRectangle) {
  const double a = 0.3;
  const Vec2 n{-std::sin(a), std::cos(a)};
  const Fragment f = rectangular_fragment({0, 0}, 3.0 * n, 1e-6, 2e-6, 1e-6);  // normal need not be unit
  // The bottom edge is perpendicular to n, at depth 2 um along -n.
  const Vec2 bottom = f.shape[1] - f.shape[0];
  EXPECT_NEAR(dot(bottom, n), 0.0, 1e-20);
  EXPECT_NEAR(norm(bottom), 2e-6, 1e-20);
  EXPECT_NEAR(dot(f.shape[0], n), -2e-6, 1e-20);
  EXPECT_NEAR(dot(f.shape[2], n), 1e-6, 1e-20);
  EXPECT_NEAR(signed_area(f.shape.vertices()), 2e-6 * 3e-6, 1e-22);
}

TEST(Fragment, FromIndentation) {
  const double force = 0.05;
  const Fragment f = indentation_fragment({1e-4, 0}, {0, 1}, force);
  const double lc = lateral_crack_length(force);
  const double hc = lateral_crack_depth(force);
  EXPECT_EQ(f.shape[0], (Vec2{-lc, -hc}));
  EXPECT_EQ(f.shape[2], (Vec2{lc, hc}));  // clearance = hc by default
  FragmentParameters shallow;
  shallow.clearance_factor = 0.25;
  IndentationParameters full;
  full.lc_meaning = LateralLengthMeaning::kFullLength;
  const Fragment g = indentation_fragment({1e-4, 0}, {0, 1}, force, full, shallow);
  EXPECT_EQ(g.shape[2], (Vec2{0.5 * lc, 0.25 * hc}));
}

std::string rejection(Vec2 c, Vec2 n, double a, double d, double k) {
  try {
    rectangular_fragment(c, n, a, d, k);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Fragment, BadInputIsRefused) {
  EXPECT_NE(rejection({NAN, 0}, {0, 1}, 1e-6, 1e-6, 0).find("contact_point"), std::string::npos);
  EXPECT_NE(rejection({0, 0}, {0, 0}, 1e-6, 1e-6, 0).find("surface_normal = (0, 0)"), std::string::npos);
  EXPECT_NE(rejection({0, 0}, {INFINITY, 1}, 1e-6, 1e-6, 0).find("surface_normal"), std::string::npos);
  EXPECT_NE(rejection({0, 0}, {0, 1}, 0.0, 1e-6, 0).find("half_length = 0 m is out of range; allowed (0, inf) m"),
            std::string::npos);
  EXPECT_NE(rejection({0, 0}, {0, 1}, 1e-6, -1e-6, 0).find("depth = -1e-06 m"), std::string::npos);
  EXPECT_NE(rejection({0, 0}, {0, 1}, 1e-6, 1e-6, -1e-9).find("clearance = -1e-09 m is out of range; allowed [0, inf) m"),
            std::string::npos);
  EXPECT_EQ(rejection({0, 0}, {0, 1}, 1e-6, 1e-6, 0.0), "");  // no clearance is allowed
  EXPECT_THROW(indentation_fragment({0, 0}, {0, 1}, 0.0), std::invalid_argument);
  EXPECT_THROW(indentation_fragment({0, 0}, {0, 1}, -0.05), std::invalid_argument);
  FragmentParameters bad;
  bad.clearance_factor = -1.0;
  EXPECT_THROW(indentation_fragment({0, 0}, {0, 1}, 0.05, {}, bad), std::invalid_argument);
  EXPECT_THROW(validate_fragment_parameters(bad), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
