// Helpers shared by the YAML loaders of ssl_config: positions, messages, strict maps, file reading.
#include "config/yaml_support.hpp"

#include <fstream>
#include <sstream>

namespace ssl::config::detail {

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

namespace {

std::string fieldPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

std::optional<Failure> entries(const YAML::Node& node, const std::string& path, int line,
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

std::optional<Failure> requireKeys(const Entries& e, const std::string& path,
                                   const std::vector<std::string>& required, int line) {
  for (const std::string& r : required) {
    if (e.nodes.count(r) == 0)
      return Failure{line, fieldPath(path, r) + ": missing required field"};
  }
  return std::nullopt;
}

int lineForMessage(const std::map<std::string, int>& lines, const std::string& message,
                   int fallback) {
  std::string field = message.substr(0, message.find(':'));
  while (!field.empty()) {
    if (auto it = lines.find(field); it != lines.end()) return it->second;
    const std::size_t cut = field.find_last_of(".[");
    if (cut == std::string::npos) break;
    field.resize(cut);
  }
  return fallback;
}

Error located(const std::string& name, int line, const std::string& message) {
  return Error{name + ":" + std::to_string(line) + ": " + message};
}

std::optional<Error> parseDocument(
    const std::string& text, const std::string& name,
    const std::function<std::optional<Failure>(const YAML::Node& root)>& read) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (auto f = read(root)) return located(name, f->line, f->message);
  } catch (const YAML::Exception& e) {
    return located(name, e.mark.line >= 0 ? e.mark.line + 1 : 1, "YAML syntax error: " + e.msg);
  }
  return std::nullopt;
}

Result<std::string> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{path + ": read error"};
  return text.str();
}

}  // namespace ssl::config::detail
