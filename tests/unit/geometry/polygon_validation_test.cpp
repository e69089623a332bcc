// Polygons from outside: every defect is refused with a message that names it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kerf/geometry/polygon.h"

namespace kerf {
namespace {

// The message ConvexPolygon::validated throws, or "" when it accepts.
std::string rejection(std::vector<Vec2> v) {
  try {
    ConvexPolygon::validated(v, "grain 7");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_rejected(std::vector<Vec2> v, const std::string& phrase) {
  const std::string message = rejection(v);
  EXPECT_NE(message.find("grain 7"), std::string::npos) << message;
  EXPECT_NE(message.find(phrase), std::string::npos) << message;
}

TEST(PolygonValidation, AcceptsConvexCounterClockwise) {
  EXPECT_EQ(rejection({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), "");
  EXPECT_EQ(rejection({{0, 0}, {1e-6, 0}, {0, 1e-6}}), "");
}

TEST(PolygonValidation, RefusesTooFewVertices) { expect_rejected({{0, 0}, {1, 0}}, "2 vertices; allowed 3 to 16"); }

TEST(PolygonValidation, RefusesTooManyVertices) {
  std::vector<Vec2> v;
  for (int k = 0; k < 17; ++k) v.push_back({std::cos(k * 0.3695), std::sin(k * 0.3695)});
  expect_rejected(v, "17 vertices; allowed 3 to 16");
}

TEST(PolygonValidation, RefusesNonFiniteCoordinates) {
  expect_rejected({{0, 0}, {std::nan(""), 0}, {0, 1}}, "vertex 1");
  expect_rejected({{0, 0}, {1, 0}, {0, std::numeric_limits<double>::infinity()}}, "not finite");
}

TEST(PolygonValidation, RefusesRepeatedVertices) {
  expect_rejected({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "vertices 1 and 2 coincide");
}

TEST(PolygonValidation, RefusesClockwise) {
  expect_rejected({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, "clockwise");
}

TEST(PolygonValidation, RefusesCollinearVertex) {
  expect_rejected({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}, "vertex 1 is collinear");
}

TEST(PolygonValidation, RefusesNonConvex) {
  // An arrowhead: vertex 2 turns right.
  expect_rejected({{0, 0}, {2, 1}, {0, 0.5}, {-2, 1}}, "not convex at vertex");
}

TEST(PolygonValidation, RefusesSelfIntersectingStar) {
  // A pentagram: every turn is to the left, but it winds twice.
  std::vector<Vec2> v;
  for (int k = 0; k < 5; ++k) {
    const double a = 2.0 * 2.0 * M_PI * k / 5;
    v.push_back({std::cos(a), std::sin(a)});
  }
  expect_rejected(v, "winds 2");
}

TEST(PolygonValidation, RefusesAllVerticesCoincident) {
  expect_rejected({{1, 1}, {1, 1}, {1, 1}}, "all vertices coincide");
}

}  // namespace
}  // namespace kerf
