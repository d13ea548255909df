// Helpers shared by the YAML loaders of ssl_config (internal: not installed, not public).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/result.hpp"

namespace ssl::config::detail {

// A parse failure: the 1-based line and "field: message"; the file name is added at the top.
struct Failure {
  int line = 1;
  std::string message;
};

// The 1-based line where `node` starts, or `fallback` when yaml-cpp has no position for it
// (e.g. a node looked up under a missing key).
int lineOf(const YAML::Node& node, int fallback);

// How a node looks, for "expected ..., got X" messages: "'text'" for a scalar, "a list",
// "a map" or "nothing".
std::string describe(const YAML::Node& node);

// The entries of a map by key, with the 1-based line of each key.
struct Entries {
  std::map<std::string, YAML::Node> nodes;
  std::map<std::string, int> lines;
};

// Reads the map `node` (at field path `path`, "" for the document root) into `out`. Refuses a
// non-map ("path: expected a map with keys a, b, got X" at the node's line, `line` when it
// has none), a non-scalar key ("path: keys must be plain names"), a key not in `allowed`
// ("path.key: unknown key (expected one of: a, b)") and a repeated key ("path.key: duplicate
// key"), each at the key's line.
std::optional<Failure> entries(const YAML::Node& node, const std::string& path, int line,
                               const std::vector<std::string>& allowed, Entries* out);

// Checks that every key of `required` is in `e` (the map at field path `path`); the first one
// missing is reported at `line` as "path.key: missing required field".
std::optional<Failure> requireKeys(const Entries& e, const std::string& path,
                                   const std::vector<std::string>& required, int line);

// The line of the field a validator's message starts with ("patterns[1].radius_m: ..."),
// looked up in `lines` (field path -> line), falling back to its parents ("patterns[1]",
// "patterns") and then to `fallback`.
int lineForMessage(const std::map<std::string, int>& lines, const std::string& message,
                   int fallback);

// The error a loader returns: "name:line: message".
Error located(const std::string& name, int line, const std::string& message);

// Loads the YAML document `text` and runs `read` on its root; returns the Failure `read`
// reports as "name:line: message". yaml-cpp reports errors by throwing (while loading and
// while reading nodes): they become "name:line: YAML syntax error: ..." (line 1 when it has
// none), so nothing escapes this function.
std::optional<Error> parseDocument(
    const std::string& text, const std::string& name,
    const std::function<std::optional<Failure>(const YAML::Node& root)>& read);

// The most a configuration file (YAML) may hold: the largest shipped is a few kB; anything
// near this is not a configuration (a log, an image, /dev/zero behind a symbolic link).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;  // 1 MiB

// The whole content of the regular file at `path`. Refuses, naming the file, what cannot be
// opened ("path: cannot open"), what is not a regular file ("path:
// not a regular file (a directory)": a FIFO or a device would block or never end) and what is
// larger than `max_bytes` ("path: larger than 1048576 bytes: not a configuration file").
Result<std::string> readFile(const std::string& path, std::size_t max_bytes = kMaxConfigFileBytes);

}  // namespace ssl::config::detail
