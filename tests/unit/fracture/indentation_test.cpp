// Indentation fracture (docs/model.md section 4): the worked values, the formulas' scaling, the
// half-length choice and the range checks.
#include "physics/fracture/indentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace kerf {
namespace {

// docs/model.md section 4: "Worked values at FN = 0.05 N: lc = 1.08 um, hc = 2.48 um,
// hc_m = 3.98 um". Tested to the digits given: within half a unit of the last digit.
TEST(Indentation, WorkedValuesAtFiftyMillinewtons) {
  const double force = 0.05;
  EXPECT_NEAR(lateral_crack_length(force) * 1e6, 1.08, 0.005);
  EXPECT_NEAR(lateral_crack_depth(force) * 1e6, 2.48, 0.005);
  EXPECT_NEAR(median_crack_depth(force) * 1e6, 3.98, 0.005);
}

TEST(Indentation, FormulasWrittenOutFromTheModel) {
  // The formulas of section 4 with Table 2's constants, evaluated here independently.
  const double force = 0.0731;
  const double lc = 13.75e-6 * std::pow(force, 0.85);
  const double cot_psi = 1.0 / std::tan(std::numbers::pi / 4.0);
  const double hc = 2.65 * std::pow(std::numbers::pi * std::sqrt(2.0) / cot_psi, -1.0 / 3.0) *
                    std::sqrt(2.0 * force / 10.6e9) / 2.0;
  const double hcm = std::pow((1.0 / 7.0) * force / 9.0e5, 2.0 / 3.0);
  EXPECT_NEAR(lateral_crack_length(force), lc, 1e-14 * lc);
  EXPECT_NEAR(lateral_crack_depth(force), hc, 1e-14 * hc);
  EXPECT_NEAR(median_crack_depth(force), hcm, 1e-14 * hcm);
}

TEST(Indentation, ScalingWithForce) {
  // lc ~ FN^n_n, hc ~ FN^(1/2), hc_m ~ FN^(2/3): doubling the force multiplies them by 2^n.
  const double f = 0.04;
  EXPECT_NEAR(lateral_crack_length(2 * f) / lateral_crack_length(f), std::pow(2.0, 0.85), 1e-13);
  EXPECT_NEAR(lateral_crack_depth(2 * f) / lateral_crack_depth(f), std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(median_crack_depth(2 * f) / median_crack_depth(f), std::pow(2.0, 2.0 / 3.0), 1e-13);
  EXPECT_EQ(lateral_crack_length(0.0), 0.0);
  EXPECT_EQ(lateral_crack_depth(0.0), 0.0);
  EXPECT_EQ(median_crack_depth(0.0), 0.0);
}

TEST(Indentation, IndenterAngleEntersAsCubeRootOfCotangent) {
  // hc ~ (pi sqrt(2) / cot psi)^(-1/3) = (cot psi)^(1/3) / (pi sqrt(2))^(1/3).
  IndentationParameters p;
  p.psi_deg = 68.0;
  const double ratio = lateral_crack_depth(0.05, p) / lateral_crack_depth(0.05);
  const double cot68 = 1.0 / std::tan(68.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(ratio, std::cbrt(cot68), 1e-13);
}

TEST(Indentation, FragmentHalfLengthFollowsTheChoice) {
  const double lc = lateral_crack_length(0.05);
  EXPECT_EQ(IndentationParameters{}.lc_meaning, LateralLengthMeaning::kHalfLength);
  EXPECT_EQ(fragment_half_length(0.05), lc);  // the fragment spans 2 lc
  IndentationParameters full;
  full.lc_meaning = LateralLengthMeaning::kFullLength;
  EXPECT_EQ(fragment_half_length(0.05, full), 0.5 * lc);  // it spans lc
}

TEST(Indentation, CracksBundleAndThreshold) {
  const IndentationCracks c = indentation_cracks(0.05);
  EXPECT_EQ(c.normal_force, 0.05);
  EXPECT_EQ(c.lateral_length, lateral_crack_length(0.05));
  EXPECT_EQ(c.lateral_depth, lateral_crack_depth(0.05));
  EXPECT_EQ(c.median_depth, median_crack_depth(0.05));
  EXPECT_EQ(c.fragment_half_length, fragment_half_length(0.05));
  EXPECT_TRUE(c.above_critical);
  EXPECT_FALSE(indentation_cracks(0.03).above_critical);  // "above" F_crit: strictly
  EXPECT_FALSE(indentation_cracks(0.01).above_critical);
}

TEST(Indentation, DefaultsMatchTheBuiltinSilicon) {
  // Table 2 and section 4 give K_Ic, F_crit and HV of Si twice; the two must agree.
  const std::optional<Material> si = find_builtin_material("Si");
  ASSERT_TRUE(si.has_value());
  const IndentationParameters defaults;
  const IndentationParameters from_si = indentation_parameters_for(*si);
  EXPECT_EQ(from_si.fracture_toughness, defaults.fracture_toughness);
  EXPECT_EQ(from_si.critical_force, defaults.critical_force);
  EXPECT_EQ(from_si.vickers_hardness, defaults.vickers_hardness);
  EXPECT_EQ(defaults.fracture_toughness, 9.0e5);
  // A material without fracture constants cannot be the surface.
  const std::optional<Material> sic = find_builtin_material("SiC");
  ASSERT_TRUE(sic.has_value());
  EXPECT_THROW(indentation_parameters_for(*sic), std::invalid_argument);
}

std::string rejection(const IndentationParameters& p) {
  try {
    validate_indentation_parameters(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Indentation, EachFieldIsRangeChecked) {
  EXPECT_EQ(rejection({}), "");
  struct Case {
    const char* field;
    void (*set)(IndentationParameters&);
    const char* value_text;
    const char* range_text;
  };
  const Case cases[] = {
      {"beta_n_um", [](IndentationParameters& p) { p.beta_n_um = -1.0; }, "-1", "(0, inf) um/N^n_n"},
      {"n_n", [](IndentationParameters& p) { p.n_n = 0.0; }, "0", "(0, 2]"},
      {"n_n", [](IndentationParameters& p) { p.n_n = 2.5; }, "2.5", "(0, 2]"},
      {"beta_si", [](IndentationParameters& p) { p.beta_si = NAN; }, "nan", "(0, inf)"},
      {"alpha", [](IndentationParameters& p) { p.alpha = 0.0; }, "0", "(0, inf)"},
      {"psi_deg", [](IndentationParameters& p) { p.psi_deg = 90.0; }, "90", "(0, 90) degrees"},
      {"vickers_hardness", [](IndentationParameters& p) { p.vickers_hardness = INFINITY; }, "inf", "(0, inf) Pa"},
      {"eps", [](IndentationParameters& p) { p.eps = -0.1; }, "-0.1", "(0, inf)"},
      {"fracture_toughness", [](IndentationParameters& p) { p.fracture_toughness = 0.0; }, "0",
       "(0, inf) Pa sqrt(m)"},
      {"critical_force", [](IndentationParameters& p) { p.critical_force = -0.03; }, "-0.03", "[0, inf) N"},
      {"lc_meaning", [](IndentationParameters& p) { p.lc_meaning = static_cast<LateralLengthMeaning>(7); }, "7",
       "kHalfLength or kFullLength"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    IndentationParameters p;
    c.set(p);
    const std::string message = rejection(p);
    EXPECT_NE(message.find(std::string(c.field) + " = " + c.value_text), std::string::npos) << message;
    EXPECT_NE(message.find(c.range_text), std::string::npos) << message;
    EXPECT_THROW(lateral_crack_length(0.05, p), std::invalid_argument);
  }
}

TEST(Indentation, ForceIsRangeChecked) {
  for (double bad : {-1e-9, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    EXPECT_THROW(lateral_crack_length(bad), std::invalid_argument);
    EXPECT_THROW(lateral_crack_depth(bad), std::invalid_argument);
    EXPECT_THROW(median_crack_depth(bad), std::invalid_argument);
    EXPECT_THROW(indentation_cracks(bad), std::invalid_argument);
  }
  try {
    lateral_crack_depth(-2.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lateral_crack_depth: normal_force = -2 N"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kerf
