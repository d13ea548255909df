// Reading a YAML document: yaml-cpp's exceptions and the readers' failures as "FILE:LINE: ..."
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "base/result.hpp"
#include "yaml/failure.hpp"

namespace ssl::yaml {

// The error a loader returns: "name:line: message".
Error located(const std::string& name, int line, const std::string& message);

// Loads the YAML document `text` and runs `read` on its root; returns the Failure `read`
// reports as "name:line: message". yaml-cpp reports errors by throwing (while loading and
// while reading nodes): they become "name:line: YAML syntax error: ..." (line 1 when it has
// none), so nothing escapes this function.
std::optional<Error> parseDocument(const std::string& text, const std::string& name,
                                   const std::function<Fail(const YAML::Node& root)>& read);

// The line of the field a validator's message starts with ("patterns[1].radius_m: ..."),
// looked up in `lines` (field path -> line), falling back to its parents ("patterns[1]",
// "patterns") and then to `fallback`.
int lineForMessage(const std::map<std::string, int>& lines, const std::string& message,
                   int fallback);

}  // namespace ssl::yaml
