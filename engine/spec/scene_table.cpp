#include "spec/scene_table.h"

#include <cctype>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "contact/material.h"
#include "scene/grit.h"
#include "kerf/json/scene_choices.h"
#include "spec/number_range.h"
#include "spec/parameters.h"
#include "kerf/util/format.h"

namespace kerf {

namespace pb = google::protobuf;

namespace {

// The anchor GitHub gives a heading: lower case, spaces to hyphens, other punctuation dropped.
std::string heading_anchor(std::string_view heading) {
  std::string anchor;
  for (const char c : heading) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') {
      anchor.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    } else if (c == ' ') {
      anchor.push_back('-');
    }
  }
  return anchor;
}

// "([model.md 4.2](model.md#42-the-grains-event-rule))" for the heading "### 4.2 The grain's ...".
std::string model_link(std::string_view model_md, const std::string& section, const std::string& path) {
  std::istringstream lines{std::string(model_md)};
  for (std::string line; std::getline(lines, line);) {
    const size_t text = line.find_first_not_of('#');
    if (text == 0 || text == std::string::npos || line[text] != ' ') continue;
    const std::string heading = line.substr(text + 1);
    if (heading.rfind(section + " ", 0) == 0 || heading.rfind(section + ". ", 0) == 0) {
      return "([model.md " + section + "](model.md#" + heading_anchor(heading) + "))";
    }
  }
  throw std::invalid_argument(path + ": docs/model.md has no section " + section);
}

std::string default_text(const SceneParameter& p) {
  const v1::Parameter& d = *p.definition;
  switch (d.default_case()) {
    case v1::Parameter::kDefaultNumber: return format_number(d.default_number());
    case v1::Parameter::kDefaultFlag: return d.default_flag() ? "true" : "false";
    case v1::Parameter::kDefaultText: return d.default_text();
    case v1::Parameter::kDefaultRule: return d.default_rule();
    case v1::Parameter::DEFAULT_NOT_SET: break;
  }
  return p.is_choice() ? p.field->enum_type()->FindValueByNumber(0)->name() : "(not set)";
}

std::string material_names() {
  std::string names;
  for (const Material& m : builtin_materials()) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

std::string allowed_text(const SceneParameter& p) {
  const v1::Parameter& d = *p.definition;
  if (p.is_choice()) return choice_names(p.field->enum_type());
  if (p.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_BOOL) return "true, false";
  if (d.names() == v1::NameTable::grit) return known_grit_names();
  if (d.names() == v1::NameTable::material) return material_names();
  std::string text;
  if (const std::optional<NumberRange> range = declared_range(d)) text = range->interval();
  if (!d.range_rule().empty()) text += (text.empty() ? "" : "; ") + d.range_rule();
  return text.empty() ? "any " + std::string(p.field->type_name()) : text;
}

// A table cell: a bar inside would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::string scene_table_markdown(std::string_view model_md) {
  std::string out =
      "# Scene keys\n"
      "\n"
      "<!-- Printed by kerf-scene-table from the (param) options of proto/kerf/v1/scene.proto;\n"
      "     a test fails when this file differs. Edit scene.proto, then run\n"
      "     build/ci/bin/kerf-scene-table docs/model.md > docs/scenes.md -->\n"
      "\n"
      "Every key of a scene ([engine.md](engine.md#scenes)), by its dotted path as `--set` takes it.\n"
      "A key left out takes its default; a default in words follows from other keys. A value\n"
      "outside what is allowed is refused with a message naming the key, the value and the range.\n"
      "Units are SI unless the key's name says otherwise; \"model.md N\" is the section of\n"
      "[the model](model.md) that explains the key.\n"
      "\n"
      "| key | default | allowed | unit | what it is |\n"
      "|---|---|---|---|---|\n";
  for (const SceneParameter& p : scene_parameters()) {
    const v1::Parameter& d = *p.definition;
    std::string what = d.doc();
    if (!d.model_section().empty()) what.append(" ").append(model_link(model_md, d.model_section(), p.path));
    out.append("| `").append(p.path).append("` | ").append(cell(default_text(p))).append(" | ");
    out.append(cell(allowed_text(p))).append(" | ").append(cell(d.unit())).append(" | ").append(cell(what));
    out.append(" |\n");
  }
  return out;
}

}  // namespace kerf
