// Entries: a strict YAML map (known keys only, each once) with the line of each key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "yaml/failure.hpp"

namespace ssl::yaml {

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
Fail entries(const YAML::Node& node, const std::string& path, int line,
             const std::vector<std::string>& allowed, Entries* out);

// Checks that every key of `required` is in `e` (the map at field path `path`); the first one
// missing is reported at `line` as "path.key: missing required field".
Fail requireKeys(const Entries& e, const std::string& path,
                 const std::vector<std::string>& required, int line);

}  // namespace ssl::yaml
