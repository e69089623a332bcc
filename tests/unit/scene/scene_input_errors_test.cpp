// Every bad input to the grain builders is refused with a message naming what was wrong, its
// value and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/grain_shapes.h"
#include "scene/grit.h"
#include "scene/size_sampler.h"
#include "scene/standard_normal.h"
#include "scene/voronoi.h"

namespace kerf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the std::invalid_argument that `f` throws ("" if it throws none).
std::string invalid_argument_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Expects `f` to throw std::invalid_argument whose message holds every one of `parts`.
void expect_refused(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  const std::string message = invalid_argument_of(f);
  ASSERT_FALSE(message.empty()) << "accepted input that should be refused (expected: " << *parts.begin() << ")";
  for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(SceneInputErrors, UnknownGritNamesTheKnownOnes) {
  expect_refused([] { require_grit("F1200"); }, {"unknown grit 'F1200'", "F400, F500, F600, F800"});
  expect_refused([] { require_grit(""); }, {"unknown grit ''"});
}

TEST(SceneInputErrors, GritSizesMustBeOrderedPositiveAndFinite) {
  expect_refused([] { fit_lognormal(12.8, 12.8, 5.0); }, {"ds3_um = 12.8", "greater than ds50_um = 12.8"});
  expect_refused([] { fit_lognormal(10.0, 12.8, 5.0); }, {"ds3_um = 10", "ds50_um = 12.8"});
  expect_refused([] { fit_lognormal(25.0, 12.8, 12.8); }, {"ds94_um = 12.8", "less than ds50_um"});
  expect_refused([] { fit_lognormal(25.0, 12.8, 20.0); }, {"ds94_um = 20"});
  expect_refused([] { fit_lognormal(kNaN, 12.8, 5.0); }, {"ds3_um = nan", "positive finite"});
  expect_refused([] { fit_lognormal(25.0, kNaN, 5.0); }, {"ds50_um = nan"});
  expect_refused([] { fit_lognormal(25.0, 12.8, kNaN); }, {"ds94_um = nan"});
  expect_refused([] { fit_lognormal(kInf, 12.8, 5.0); }, {"ds3_um = inf"});
  expect_refused([] { fit_lognormal(25.0, 12.8, -5.0); }, {"ds94_um = -5", "positive finite"});
  expect_refused([] { fit_lognormal(25.0, 12.8, 0.0); }, {"ds94_um = 0"});
  expect_refused([] { fit_lognormal(25.0, -12.8, -30.0); }, {"ds50_um = -12.8"});
}

TEST(SceneInputErrors, LognormalParametersMustBeFiniteWithPositiveSigma) {
  expect_refused([] { lognormal_size(2.5, -0.1); }, {"sigma = -0.1", "positive and finite"});
  expect_refused([] { lognormal_size(2.5, 0.0); }, {"sigma = 0"});
  expect_refused([] { lognormal_size(2.5, kNaN); }, {"sigma = nan"});
  expect_refused([] { lognormal_size(2.5, kInf); }, {"sigma = inf"});
  expect_refused([] { lognormal_size(kNaN, 0.4); }, {"mu = nan", "finite"});
  expect_refused([] { lognormal_size(-kInf, 0.4); }, {"mu = -inf"});
}

TEST(SceneInputErrors, SamplerRefusesBadCountsAndDistributions) {
  std::mt19937_64 rng(1);
  expect_refused([&] { draw_sizes_m({2.5, 0.4}, -1, rng); }, {"grain count = -1"});
  expect_refused([&] { draw_sizes_m({2.5, -0.4}, 10, rng); }, {"sigma = -0.4"});
  expect_refused([&] { grain_shapes(10, LognormalSize{kNaN, 0.4}, 1); }, {"mu = nan"});
}

TEST(SceneInputErrors, NormalQuantileRefusesProbabilitiesOutsideTheOpenInterval) {
  for (double p : {0.0, 1.0, -0.5, 1.5, kNaN}) {
    expect_refused([p] { standard_normal_quantile(p); }, {"p = ", "outside the open interval (0, 1)"});
  }
}

TEST(SceneInputErrors, VoronoiRefusesBadRectanglesCountsAndSites) {
  const Aabb box{{0.0, 0.0}, {1.0, 1.0}};
  expect_refused([&] { random_voronoi(box, 0, 1); }, {"cell count = 0", "1 or more"});
  expect_refused([&] { random_voronoi(box, 10, 1, -1); }, {"lloyd_iterations = -1"});
  expect_refused([] { random_voronoi(Aabb{{0, 0}, {0, 1}}, 10, 1); }, {"rectangle", "positive width and height"});
  expect_refused([] { random_voronoi(Aabb{{0, 0}, {kNaN, 1}}, 10, 1); }, {"(nan, 1)"});
  expect_refused([&] { voronoi_cell_vertices(box, std::vector<Vec2>{{0.5, 0.5}, {1.5, 0.5}}); },
                 {"site 1 = (1.5, 0.5)", "not inside"});
  expect_refused([&] { voronoi_cell_vertices(box, std::vector<Vec2>{{0.5, 0.5}, {0.2, 0.1}, {0.5, 0.5}}); },
                 {"coincide"});
}

TEST(SceneInputErrors, GrainShapesRefuseBadSizesNamingTheEntry) {
  expect_refused([] { grain_shapes(std::vector<double>{1e-5, 0.0}, 1); }, {"grain size 1 = 0 m"});
  expect_refused([] { grain_shapes(std::vector<double>{-1e-5}, 1); }, {"grain size 0 = -1e-05 m", "positive finite"});
  expect_refused([] { grain_shapes(std::vector<double>{1e-5, 1e-5, kNaN}, 1); }, {"grain size 2 = nan"});
  expect_refused([] { grain_shapes(std::vector<double>{kInf}, 1); }, {"grain size 0 = inf"});
  expect_refused([] { grain_shapes(std::vector<double>{1e-5}, 1, -2); }, {"lloyd_iterations = -2"});
}

}  // namespace
}  // namespace kerf
