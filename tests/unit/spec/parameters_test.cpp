// Every parameter's (param) option is what the engine does: its default is what
// resolve_defaults writes, its range is where validation refuses, its choices are read by name
// from JSON and --set. The loops walk the descriptors, so a parameter added to scene.proto is
// covered without a line here.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "kerf/spec/canonical_json.h"
#include "spec/declared_parameters.h"
#include "spec/number_range.h"
#include "spec/parameters.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"
#include "spec/scene_table.h"
#include "kerf/util/format.h"

namespace kerf {
namespace {

namespace pb = google::protobuf;
namespace v1 = kerf::v1;

v1::Scene defaults() { return resolve_defaults(v1::Scene()); }

// {"fracture": {"event_rule": VALUE}} for the path "fracture.event_rule".
std::string json_setting(const std::string& path, const std::string& value_json) {
  std::string opening;
  std::string closing;
  std::string rest = path;
  for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
    opening += "{\"" + rest.substr(0, dot) + "\": ";
    closing += "}";
  }
  return opening + "{\"" + rest + "\": " + value_json + "}" + closing;
}

template <class F>
std::optional<SceneError> error_of(F&& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e;
  }
  return std::nullopt;
}

bool is_integer(const SceneParameter& p) {
  return p.is_number() && p.field->cpp_type() != pb::FieldDescriptor::CPPTYPE_DOUBLE &&
         p.field->cpp_type() != pb::FieldDescriptor::CPPTYPE_FLOAT;
}

// The nearest value of the field's type beyond `end` (outward) or within it (inward), if the
// type has one.
std::optional<double> step_from(const SceneParameter& p, double end, double toward) {
  const double next = is_integer(p) ? end + (toward > end ? 1.0 : -1.0) : std::nextafter(end, toward);
  if (p.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_UINT32 ||
      p.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_UINT64) {
    if (next < 0.0) return std::nullopt;
  }
  return next;
}

TEST(DeclaredParameters, EveryDefaultIsWhatResolveDefaultsWrites) {
  const v1::Scene s = defaults();
  int checked = 0;
  for (const SceneParameter& p : scene_parameters()) {
    SCOPED_TRACE(p.path);
    const v1::Parameter& d = *p.definition;
    const pb::Message& m = holder_of(s, p);
    const pb::Reflection* r = m.GetReflection();
    switch (d.default_case()) {
      case v1::Parameter::kDefaultNumber: EXPECT_EQ(number_value(s, p), d.default_number()); break;
      case v1::Parameter::kDefaultFlag: EXPECT_EQ(r->GetBool(m, p.field), d.default_flag()); break;
      case v1::Parameter::kDefaultText: EXPECT_EQ(r->GetString(m, p.field), d.default_text()); break;
      case v1::Parameter::kDefaultRule: EXPECT_TRUE(is_set(s, p)) << "a rule that writes nothing"; break;
      case v1::Parameter::DEFAULT_NOT_SET:
        if (p.is_choice()) {
          EXPECT_EQ(r->GetEnumValue(m, p.field), 0);
        } else {
          EXPECT_FALSE(is_set(s, p)) << "a value nobody declared";
          continue;
        }
        break;
    }
    EXPECT_TRUE(is_set(s, p));
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(DeclaredParameters, TheDefaultsAreInTheirOwnRanges) {
  EXPECT_NO_THROW(check_declared_limits(defaults()));
  EXPECT_NO_THROW(validate_scene(defaults()));
}

TEST(DeclaredParameters, JustOutsideEachRangeIsRefusedNamingKeyValueAndRange) {
  int refused = 0;
  for (const SceneParameter& p : scene_parameters()) {
    const std::optional<NumberRange> range = declared_range(*p.definition);
    if (!range) continue;
    for (const auto& [end, open, outward] : {std::tuple{range->lo, range->lo_open, -INFINITY},
                                             std::tuple{range->hi, range->hi_open, INFINITY}}) {
      if (!std::isfinite(end)) continue;
      const std::optional<double> outside = open ? std::optional<double>(end) : step_from(p, end, outward);
      if (!outside) continue;  // an unsigned field's 0: nothing of its type lies below
      SCOPED_TRACE(p.path + " = " + format_number(*outside));
      v1::Scene s = defaults();
      set_number(s, p, *outside);
      const std::optional<SceneError> e = error_of([&] { validate_scene(s); });
      ASSERT_TRUE(e.has_value());
      EXPECT_EQ(e->path(), p.path);
      EXPECT_EQ(std::string(e->what()),
                p.path + " = " + format_number(*outside) + " is out of range; allowed " + range->text());
      ++refused;
    }
  }
  EXPECT_GT(refused, 40);
}

TEST(DeclaredParameters, JustInsideEachRangeIsAccepted) {
  int accepted = 0;
  for (const SceneParameter& p : scene_parameters()) {
    const std::optional<NumberRange> range = declared_range(*p.definition);
    if (!range) continue;
    for (const auto& [end, open, inward] : {std::tuple{range->lo, range->lo_open, range->hi},
                                            std::tuple{range->hi, range->hi_open, range->lo}}) {
      if (!std::isfinite(end)) continue;
      const double inside = open ? *step_from(p, end, inward) : end;
      SCOPED_TRACE(p.path + " = " + format_number(inside));
      v1::Scene s = defaults();
      set_number(s, p, inside);
      // Only the parameter's own range: what depends on other fields is tested by name.
      EXPECT_NO_THROW(check_declared_limits(s));
      ++accepted;
    }
  }
  EXPECT_GT(accepted, 40);
}

TEST(DeclaredParameters, AnAbsentValueWithoutDefaultIsNotChecked) {
  // grains.lognormal_mu declares [-2, 6] and no default: absent, it is not refused.
  const v1::Scene s = defaults();
  ASSERT_FALSE(s.grains().has_lognormal_mu());
  EXPECT_NO_THROW(check_declared_limits(s));
  v1::Scene bad = s;
  bad.mutable_grains()->set_lognormal_mu(7.0);
  bad.mutable_grains()->set_lognormal_sigma(0.5);
  EXPECT_EQ(error_of([&] { validate_scene(bad); })->path(), "grains.lognormal_mu");
}

TEST(DeclaredParameters, MaterialsAreTheEnginesNames) {
  for (const char* path : {"grains.material", "wire.material", "surface.material"}) {
    v1::Scene s = defaults();
    apply_override(s, std::string(path) + "=unobtainium");
    const std::optional<SceneError> e = error_of([&] { validate_scene(s); });
    ASSERT_TRUE(e.has_value()) << path;
    EXPECT_EQ(e->path(), path);
    EXPECT_EQ(std::string(e->what()), std::string(path) + " = 'unobtainium' is not known; allowed: SiC, steel, Si");
  }
}

TEST(Choices, EveryNameRoundTripsThroughJsonSetAndTheCanonicalText) {
  int names = 0;
  for (const SceneParameter& p : scene_parameters()) {
    if (!p.is_choice()) continue;
    const pb::EnumDescriptor* choice = p.field->enum_type();
    for (int k = 0; k < choice->value_count(); ++k) {
      const std::string name = choice->value(k)->name();
      SCOPED_TRACE(p.path + " = " + name);
      const v1::Scene from_json = parse_scene_json(json_setting(p.path, "\"" + name + "\""), "test");
      const pb::Message& m = holder_of(from_json, p);
      EXPECT_TRUE(is_set(from_json, p));
      EXPECT_EQ(m.GetReflection()->GetEnumValue(m, p.field), choice->value(k)->number());
      v1::Scene from_set;
      apply_override(from_set, p.path + "=" + name);
      EXPECT_EQ(from_set.SerializeAsString(), from_json.SerializeAsString());
      EXPECT_NE(canonical_json(resolve_defaults(from_json)).find("\"" + p.field->name() + "\":\"" + name + "\""),
                std::string::npos);
      ++names;
    }
  }
  EXPECT_GE(names, 25);
}

TEST(Choices, AnUnknownNameOrANumberIsRefusedWithTheAllowedNames) {
  for (const SceneParameter& p : scene_parameters()) {
    if (!p.is_choice()) continue;
    SCOPED_TRACE(p.path);
    std::string allowed;
    for (int k = 0; k < p.field->enum_type()->value_count(); ++k) {
      allowed += (k ? ", " : "") + p.field->enum_type()->value(k)->name();
    }
    const std::string expected = p.path + " = 'Gear5' is not known; allowed: " + allowed;
    std::optional<SceneError> e = error_of([&] { parse_scene_json(json_setting(p.path, "\"Gear5\""), "f.json"); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->path(), p.path);
    EXPECT_EQ(std::string(e->what()), expected);
    v1::Scene s;
    e = error_of([&] { apply_override(s, p.path + "=Gear5"); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->path(), p.path);
    EXPECT_EQ(std::string(e->what()), expected);
    // protobuf's JSON reading would take the value's number; a scene takes names only.
    e = error_of([&] { parse_scene_json(json_setting(p.path, "1"), "f.json"); });
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(std::string(e->what()), p.path + " = 1 is not known; allowed: " + allowed);
    e = error_of([&] { apply_override(s, p.path + "=1"); });
    ASSERT_TRUE(e.has_value());
  }
}

TEST(Choices, CamelCaseKeysOfJsonAreCheckedToo) {
  const std::optional<SceneError> e =
      error_of([] { parse_scene_json(R"({"fracture": {"eventRule": "every_step"}})", "f.json"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->path(), "fracture.event_rule");
  EXPECT_EQ(parse_scene_json(R"({"fracture": {"eventRule": "first_peak"}})", "f.json").fracture().event_rule(),
            v1::Fracture::EventRule::first_peak);
}

TEST(SceneTable, OneRowPerParameterLinkingTheModelsHeadings) {
  const std::string model = "# The model\n## 1. What is simulated\n### 2.2 The area law (Eq. 1-2): pairs\n"
                            "### 2.3 x\n### 2.4 x\n## 3. x\n## 4. x\n### 4.1 x\n### 4.2 The grain's event rule\n"
                            "### 4.3 x\n## 5. x\n## 6. x\n### 7.1 x\n### 7.2 x\n## 8. x\n";
  const std::string table = scene_table_markdown(model);
  size_t rows = 0;
  for (size_t at = 0; (at = table.find("\n| `", at)) != std::string::npos; ++at) ++rows;
  EXPECT_EQ(rows, scene_parameters().size());
  EXPECT_NE(table.find("| `wire.speed_m_per_s` | 10 | (0, 100] | m/s | v_wire, along +x |"), std::string::npos);
  EXPECT_NE(table.find("([model.md 4.2](model.md#42-the-grains-event-rule))"), std::string::npos);
  EXPECT_NE(table.find("([model.md 2.2](model.md#22-the-area-law-eq-1-2-pairs))"), std::string::npos);
  EXPECT_NE(table.find("| `numerics.integrator` | velocity_verlet | velocity_verlet, gear5 |"), std::string::npos);
  EXPECT_NE(table.find("v\\|v\\|"), std::string::npos);  // a bar in a cell does not end it
  // A heading the model no longer has is an error, not a dead link.
  EXPECT_THROW(scene_table_markdown("# The model\n## 1. What is simulated\n"), std::invalid_argument);
}

}  // namespace
}  // namespace kerf
