// Reading a YAML document: positions of failures, exceptions turned into messages.
#include "yaml/document.hpp"

namespace ssl::yaml {

Error located(const std::string& name, int line, const std::string& message) {
  return Error{name + ":" + std::to_string(line) + ": " + message};
}

std::optional<Error> parseDocument(const std::string& text, const std::string& name,
                                   const std::function<Fail(const YAML::Node& root)>& read) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (auto f = read(root)) return located(name, f->line, f->message);
  } catch (const YAML::Exception& e) {
    return located(name, e.mark.line >= 0 ? e.mark.line + 1 : 1, "YAML syntax error: " + e.msg);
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

}  // namespace ssl::yaml
