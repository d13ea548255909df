// A strict YAML map: unknown, duplicate and missing keys refused at their lines.
#include "yaml/entries.hpp"

#include "yaml/node_text.hpp"

namespace ssl::yaml {

Fail entries(const YAML::Node& node, const std::string& path, int line,
             const std::vector<std::string>& allowed, Entries* out) {
  std::string keys;
  for (const std::string& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
  const std::string label = path.empty() ? "" : path + ": ";
  const int node_line = lineOf(node, line);
  if (!node.IsMap()) {
    return Failure{node_line,
                   label + "expected a map with keys " + keys + ", got " + describe(node)};
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const int key_line = lineOf(it->first, node_line);
    if (!it->first.IsScalar()) return Failure{key_line, label + "keys must be plain names"};
    const std::string& k = it->first.Scalar();
    const std::string field = fieldPath(path, k);
    bool known = false;
    for (const std::string& a : allowed) known = known || a == k;
    if (!known) return Failure{key_line, field + ": unknown key (expected one of: " + keys + ")"};
    if (out->nodes.count(k) != 0) return Failure{key_line, field + ": duplicate key"};
    out->nodes[k] = it->second;
    out->lines[k] = key_line;
  }
  return std::nullopt;
}

Fail requireKeys(const Entries& e, const std::string& path,
                 const std::vector<std::string>& required, int line) {
  for (const std::string& r : required) {
    if (e.nodes.count(r) == 0)
      return Failure{line, fieldPath(path, r) + ": missing required field"};
  }
  return std::nullopt;
}

}  // namespace ssl::yaml
