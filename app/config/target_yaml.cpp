// Target YAML loader: strict schema (unknown keys, missing fields, wrong types) then
// validateTarget.
#include "config/target_yaml.hpp"

#include <map>
#include <string>
#include <vector>

#include "yaml/document.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::config {
namespace {

using yaml::Fail;
using yaml::Failure;
using yaml::Section;

constexpr yaml::Style kStyle{yaml::Style::At::kValue};

// [x, y]: "expected a list of 2 numbers [x, y]".
Fail point(const yaml::Value& v, Eigen::Vector2d* out) {
  if (!v.isList() || v.size() != 2) {
    return v.bad("expected a list of 2 numbers [x, y], got " +
                 (v.isList() ? std::to_string(v.size()) + " elements" : yaml::describe(v.node())));
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (auto f = v.item(i).real(&(*out)[static_cast<Eigen::Index>(i)])) return f;
  }
  return std::nullopt;
}

// Fills `t`; `lines` gets each field's line, so validateTarget's messages get one.
Fail readTarget(const YAML::Node& root, Section::Lines* lines, TargetGeometry* t) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Section top;
  if (auto f =
          Section::open(root, "", 1, {"name", "p", "sheet", "patterns"}, &top, kStyle, lines)) {
    return f;
  }
  if (auto f = top.require({"p", "sheet", "patterns"})) return f;
  if (auto f = top.string("name", &t->name)) return f;
  if (auto f = top.real("p", &t->p)) return f;

  Section sheet;
  const std::vector<std::string> sheet_keys = {"width_m", "height_m", "centre_m"};
  if (auto f = top.open("sheet", sheet_keys, &sheet)) return f;
  if (auto f = sheet.require(sheet_keys)) return f;
  if (auto f = sheet.real("width_m", &t->sheet.width_m)) return f;
  if (auto f = sheet.real("height_m", &t->sheet.height_m)) return f;
  if (auto f = point(sheet.value("centre_m"), &t->sheet.centre_m)) return f;

  const yaml::Value pats = top.value("patterns");
  if (!pats.isList()) {
    return top.bad("patterns", "expected a list of patterns, got " + yaml::describe(pats.node()));
  }
  t->patterns.clear();
  const std::vector<std::string> pattern_keys = {"role", "radius_m", "centre_m"};
  for (std::size_t i = 0; i < pats.size(); ++i) {
    const yaml::Value item = pats.item(i);
    (*lines)[item.field()] = item.line();
    Section s;
    if (auto f = Section::open(item.node(), item.field(), item.line(), pattern_keys, &s, kStyle,
                               lines)) {
      return f;
    }
    if (auto f = s.require(pattern_keys)) return f;
    Pattern p;
    if (auto f = s.choice<PatternRole>(
            "role", {{"large", PatternRole::kLarge}, {"small", PatternRole::kSmall}}, &p.role)) {
      // The file's own wording for its one enumeration.
      return s.value("role").bad("must be 'large' or 'small', got " +
                                 yaml::describe(s.node("role")));
    }
    if (auto f = s.real("radius_m", &p.radius_m)) return f;
    if (auto f = point(s.value("centre_m"), &p.centre_m)) return f;
    t->patterns.push_back(p);
  }
  return std::nullopt;
}

}  // namespace

Result<TargetGeometry> parseTargetYaml(const std::string& text, const std::string& name) {
  Section::Lines lines;
  TargetGeometry t;
  t.name.clear();
  if (auto err = yaml::parseDocument(
          text, name, [&](const YAML::Node& root) { return readTarget(root, &lines, &t); })) {
    return *err;
  }
  if (auto err = validateTarget(t)) {
    return yaml::located(name, yaml::lineForMessage(lines, *err, 1), *err);
  }
  return t;
}

Result<TargetGeometry> loadTargetYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseTargetYaml(*text, path);
}

}  // namespace ssl::config
