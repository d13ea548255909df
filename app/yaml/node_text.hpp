// How messages name a YAML node: its line, its look ("'text'", "a list"), a number's text.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace ssl::yaml {

// The 1-based line where `node` starts, or `fallback` when yaml-cpp has no position for it
// (e.g. a node looked up under a missing key).
int lineOf(const YAML::Node& node, int fallback);

// How a node looks, for "expected ..., got X" messages: "'text'" for a scalar, "a list",
// "a map" or "nothing".
std::string describe(const YAML::Node& node);

// "a list of 3 elements", or describe() for anything else.
std::string shape(const YAML::Node& node);

// `v` as std::ostream prints it ("0.1", "1e+10"): how messages show a number that was read.
std::string numberText(double v);

// "path.key", or "key" at the document root (path "").
std::string fieldPath(const std::string& path, const std::string& key);

}  // namespace ssl::yaml
