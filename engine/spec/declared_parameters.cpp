#include "spec/declared_parameters.h"

#include <optional>
#include <string>

#include "contact/material.h"
#include "spec/number_range.h"
#include "spec/parameters.h"
#include "kerf/spec/scene_error.h"

namespace kerf {

namespace pb = google::protobuf;

namespace {

void fill(v1::Scene& scene, const SceneParameter& p) {
  const v1::Parameter& d = *p.definition;
  switch (d.default_case()) {
    case v1::Parameter::kDefaultNumber: set_number(scene, p, d.default_number()); return;
    case v1::Parameter::kDefaultFlag: {
      pb::Message& m = mutable_holder_of(scene, p);
      m.GetReflection()->SetBool(&m, p.field, d.default_flag());
      return;
    }
    case v1::Parameter::kDefaultText: {
      pb::Message& m = mutable_holder_of(scene, p);
      m.GetReflection()->SetString(&m, p.field, d.default_text());
      return;
    }
    case v1::Parameter::kDefaultRule: return;
    case v1::Parameter::DEFAULT_NOT_SET:
      if (p.is_choice()) {
        pb::Message& m = mutable_holder_of(scene, p);
        m.GetReflection()->SetEnum(&m, p.field, p.field->enum_type()->FindValueByNumber(0));
      }
      return;
  }
}

void check_material(const std::string& path, const std::string& name) {
  if (find_builtin_material(name)) return;
  std::string known;
  for (const Material& m : builtin_materials()) known += (known.empty() ? "" : ", ") + m.name;
  throw SceneError(path, path + " = '" + name + "' is not known; allowed: " + known);
}

}  // namespace

void fill_declared_defaults(v1::Scene& scene) {
  for (const SceneParameter& p : scene_parameters()) {
    if (!is_set(scene, p)) fill(scene, p);
  }
}

void check_declared_limits(const v1::Scene& scene) {
  for (const SceneParameter& p : scene_parameters()) {
    if (!is_set(scene, p)) continue;
    if (p.is_number()) {
      if (const std::optional<NumberRange> range = declared_range(*p.definition)) {
        check_in_range(p.path, number_value(scene, p), *range);
      }
    } else if (p.definition->names() == v1::NameTable::material) {
      const pb::Message& m = holder_of(scene, p);
      check_material(p.path, m.GetReflection()->GetString(m, p.field));
    }
  }
}

}  // namespace kerf
