// How messages name a YAML node.
#include "yaml/node_text.hpp"

#include <sstream>

namespace ssl::yaml {

int lineOf(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

std::string shape(const YAML::Node& node) {
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " elements";
  return describe(node);
}

std::string numberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fieldPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace ssl::yaml
