// Materials: the built-in table (docs/model.md section 6) and the range checks of user input.
#include "contact/material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>

namespace kerf {
namespace {

// Table 2 of the paper as docs/model.md section 6 gives it, typed in from the document (not from
// the engine), with the model's choice of Poisson ratios.
struct TableRow {
  const char* name;
  double density, youngs_modulus, poisson_ratio, friction;
  double fracture_toughness, critical_force, vickers_hardness;
};
constexpr TableRow kTable2[] = {
    {"SiC", 3210.0, 3.30e11, 0.17, 0.7, 0.0, 0.0, 0.0},
    {"steel", 7880.0, 2.10e11, 0.29, 0.7, 0.0, 0.0, 0.0},
    {"Si", 2300.0, 1.27e11, 0.22, 0.5, 9.0e5, 0.03, 10.6e9},
};

TEST(BuiltinMaterials, EachPaperMaterialExistsWithTable2Values) {
  for (const TableRow& row : kTable2) {
    SCOPED_TRACE(row.name);
    const std::optional<Material> m = find_builtin_material(row.name);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->name, row.name);
    EXPECT_DOUBLE_EQ(m->density, row.density);
    EXPECT_DOUBLE_EQ(m->youngs_modulus, row.youngs_modulus);
    EXPECT_DOUBLE_EQ(m->poisson_ratio, row.poisson_ratio);
    EXPECT_DOUBLE_EQ(m->friction, row.friction);
    EXPECT_DOUBLE_EQ(m->fracture_toughness, row.fracture_toughness);
    EXPECT_DOUBLE_EQ(m->critical_force, row.critical_force);
    EXPECT_DOUBLE_EQ(m->vickers_hardness, row.vickers_hardness);
    EXPECT_NO_THROW(validate_material(*m));
  }
}

TEST(BuiltinMaterials, TableHoldsExactlyThePaperMaterials) {
  // Anything else would be an undocumented material a scene could pick by accident.
  EXPECT_EQ(builtin_materials().size(), std::size(kTable2));
  for (const Material& m : builtin_materials()) EXPECT_NO_THROW(validate_material(m));
}

TEST(BuiltinMaterials, LookupIsExactAndUnknownNamesAreEmpty) {
  EXPECT_FALSE(find_builtin_material("diamond").has_value());
  EXPECT_FALSE(find_builtin_material("").has_value());
  // Names are case-sensitive: "sic" is not "SiC", so a typo does not silently pick a material.
  EXPECT_FALSE(find_builtin_material("sic").has_value());
  EXPECT_FALSE(find_builtin_material("Si ").has_value());
}

// A user material that is valid in every field; each bad-field test changes one field.
Material valid_user_material() {
  Material m;
  m.name = "glass";
  m.density = 2500.0;
  m.youngs_modulus = 7.0e10;
  m.poisson_ratio = 0.25;
  m.friction = 0.4;
  return m;
}

// The message of the std::invalid_argument that validate_material throws, or "" if none.
std::string rejection(const Material& m) {
  try {
    validate_material(m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_message_has(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos)
      << "message \"" << message << "\" lacks \"" << part << "\"";
}

TEST(ValidateMaterial, AcceptsAValidUserMaterialAndTheRangeEnds) {
  EXPECT_NO_THROW(validate_material(valid_user_material()));
  // Closed ends of the allowed ranges: the incompressible limit and frictionless contact.
  Material m = valid_user_material();
  m.poisson_ratio = 0.5;
  m.friction = 0.0;
  EXPECT_NO_THROW(validate_material(m));
}

TEST(ValidateMaterial, RejectsNonPositiveDensity) {
  for (double density : {0.0, -2.0}) {
    Material m = valid_user_material();
    m.density = density;
    const std::string message = rejection(m);
    ASSERT_FALSE(message.empty()) << "density " << density << " accepted";
    expect_message_has(message, "glass");
    expect_message_has(message, "density");
    expect_message_has(message, density == 0.0 ? "= 0" : "= -2");
    expect_message_has(message, "(0, inf)");
  }
}

TEST(ValidateMaterial, RejectsNonFiniteYoungsModulus) {
  Material m = valid_user_material();
  m.youngs_modulus = std::nan("");
  std::string message = rejection(m);
  ASSERT_FALSE(message.empty());
  expect_message_has(message, "glass");
  expect_message_has(message, "youngs_modulus");
  expect_message_has(message, "nan");
  expect_message_has(message, "(0, inf)");

  // An infinitely stiff body would give an infinite contact stiffness: refused too.
  m.youngs_modulus = INFINITY;
  message = rejection(m);
  ASSERT_FALSE(message.empty());
  expect_message_has(message, "youngs_modulus");
  expect_message_has(message, "inf");
}

TEST(ValidateMaterial, RejectsPoissonRatioOutsideMinusOneToOneHalf) {
  // -1 is the open end (k_t = k_n / (2 (1 + nu)) would divide by zero); above 0.5 a solid is
  // thermodynamically impossible. Values chosen to print exactly.
  for (double nu : {-1.0, -1.5, 0.75, 0.5000000001}) {
    SCOPED_TRACE(nu);
    Material m = valid_user_material();
    m.poisson_ratio = nu;
    const std::string message = rejection(m);
    ASSERT_FALSE(message.empty()) << "poisson_ratio " << nu << " accepted";
    expect_message_has(message, "glass");
    expect_message_has(message, "poisson_ratio");
    expect_message_has(message, "(-1, 0.5]");
  }
  Material m = valid_user_material();
  m.poisson_ratio = 0.75;
  expect_message_has(rejection(m), "= 0.75");
}

TEST(ValidateMaterial, RejectsNegativeFriction) {
  Material m = valid_user_material();
  m.friction = -0.25;
  const std::string message = rejection(m);
  ASSERT_FALSE(message.empty());
  expect_message_has(message, "glass");
  expect_message_has(message, "friction");
  expect_message_has(message, "= -0.25");
  expect_message_has(message, "[0, inf)");
}

TEST(ValidateMaterial, RejectsNegativeBrittleConstants) {
  // The fracture constants are zero for non-brittle bodies, but never negative.
  Material m = valid_user_material();
  m.critical_force = -0.5;
  const std::string message = rejection(m);
  ASSERT_FALSE(message.empty());
  expect_message_has(message, "critical_force");
  expect_message_has(message, "= -0.5");
}

TEST(ValidateMaterial, RejectsEmptyName) {
  Material m = valid_user_material();
  m.name.clear();
  const std::string message = rejection(m);
  ASSERT_FALSE(message.empty());
  expect_message_has(message, "name");
}

}  // namespace
}  // namespace kerf
