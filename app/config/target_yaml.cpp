// Target YAML loader: strict schema (unknown keys, missing fields, wrong types) then
// validateTarget.
#include "config/target_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/yaml_support.hpp"

namespace ssl::config {
namespace {

using detail::describe;
using detail::Entries;
using detail::Failure;
using detail::lineOf;
using detail::located;

class Parser {
 public:
  // Field path ("patterns[1].radius_m") -> line, so validateTarget's messages get a line.
  std::map<std::string, int> lines;

  // Checks that `node` is a map with only `allowed` keys and all `required` ones present;
  // returns its entries by key and records the line of each of its fields.
  std::optional<Failure> entries(const YAML::Node& node, const std::string& path, int parent_line,
                                 const std::vector<std::string>& allowed,
                                 const std::vector<std::string>& required,
                                 std::map<std::string, YAML::Node>* out) {
    Entries e;
    if (auto f = detail::entries(node, path, parent_line, allowed, &e)) return f;
    for (const auto& [k, key_line] : e.lines) lines[path.empty() ? k : path + "." + k] = key_line;
    if (auto f = detail::requireKeys(e, path, required, lineOf(node, parent_line))) return f;
    *out = std::move(e.nodes);
    return std::nullopt;
  }

  std::optional<Failure> number(const YAML::Node& node, const std::string& field, int fallback,
                                double* out) const {
    double v = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
      return Failure{lineOf(node, fallback),
                     field + ": expected a finite number, got " + describe(node)};
    }
    *out = v;
    return std::nullopt;
  }

  std::optional<Failure> point(const YAML::Node& node, const std::string& field, int fallback,
                               Eigen::Vector2d* out) const {
    const int line = lineOf(node, fallback);
    if (!node.IsSequence() || node.size() != 2) {
      return Failure{line, field + ": expected a list of 2 numbers [x, y], got " +
                               (node.IsSequence() ? std::to_string(node.size()) + " elements"
                                                  : describe(node))};
    }
    for (std::size_t i = 0; i < 2; ++i) {
      double v = 0.0;
      if (auto f = number(node[i], field + "[" + std::to_string(i) + "]", line, &v)) return f;
      (*out)[static_cast<Eigen::Index>(i)] = v;
    }
    return std::nullopt;
  }

  std::optional<Failure> target(const YAML::Node& root, TargetGeometry* t) {
    if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
    std::map<std::string, YAML::Node> top;
    if (auto f = entries(root, "", 1, {"name", "p", "sheet", "patterns"},
                         {"p", "sheet", "patterns"}, &top)) {
      return f;
    }
    if (top.count("name") != 0) {
      const YAML::Node& n = top["name"];
      if (!n.IsScalar())
        return Failure{lineOf(n, 1), "name: expected a string, got " + describe(n)};
      t->name = n.Scalar();
    }
    if (auto f = number(top["p"], "p", 1, &t->p)) return f;

    const YAML::Node& sheet_node = top["sheet"];
    std::map<std::string, YAML::Node> sheet;
    const int sheet_line = lines["sheet"];
    if (auto f = entries(sheet_node, "sheet", sheet_line, {"width_m", "height_m", "centre_m"},
                         {"width_m", "height_m", "centre_m"}, &sheet)) {
      return f;
    }
    if (auto f = number(sheet["width_m"], "sheet.width_m", sheet_line, &t->sheet.width_m)) return f;
    if (auto f = number(sheet["height_m"], "sheet.height_m", sheet_line, &t->sheet.height_m)) {
      return f;
    }
    if (auto f = point(sheet["centre_m"], "sheet.centre_m", sheet_line, &t->sheet.centre_m)) {
      return f;
    }

    const YAML::Node& pats = top["patterns"];
    const int pats_line = lines["patterns"];
    if (!pats.IsSequence()) {
      return Failure{pats_line, "patterns: expected a list of patterns, got " + describe(pats)};
    }
    t->patterns.clear();
    for (std::size_t i = 0; i < pats.size(); ++i) {
      const std::string path = "patterns[" + std::to_string(i) + "]";
      const YAML::Node pat_node = pats[i];
      const int pat_line = lineOf(pat_node, pats_line);
      lines[path] = pat_line;
      std::map<std::string, YAML::Node> pat;
      if (auto f = entries(pat_node, path, pat_line, {"role", "radius_m", "centre_m"},
                           {"role", "radius_m", "centre_m"}, &pat)) {
        return f;
      }
      Pattern p;
      const YAML::Node& role = pat["role"];
      const std::string role_text = role.IsScalar() ? role.Scalar() : std::string();
      if (role_text == "large") {
        p.role = PatternRole::kLarge;
      } else if (role_text == "small") {
        p.role = PatternRole::kSmall;
      } else {
        return Failure{lineOf(role, pat_line),
                       path + ".role: must be 'large' or 'small', got " + describe(role)};
      }
      if (auto f = number(pat["radius_m"], path + ".radius_m", pat_line, &p.radius_m)) return f;
      if (auto f = point(pat["centre_m"], path + ".centre_m", pat_line, &p.centre_m)) return f;
      t->patterns.push_back(p);
    }
    return std::nullopt;
  }
};

}  // namespace

Result<TargetGeometry> parseTargetYaml(const std::string& text, const std::string& name) {
  Parser parser;
  TargetGeometry t;
  t.name.clear();
  if (auto err = detail::parseDocument(
          text, name, [&](const YAML::Node& root) { return parser.target(root, &t); })) {
    return *err;
  }
  if (auto err = validateTarget(t))
    return located(name, detail::lineForMessage(parser.lines, *err, 1), *err);
  return t;
}

Result<TargetGeometry> loadTargetYaml(const std::string& path) {
  Result<std::string> text = detail::readFile(path);
  if (!text) return text.error();
  return parseTargetYaml(*text, path);
}

}  // namespace ssl::config
