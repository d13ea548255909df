// Reading the controller's configuration from a map inside a larger YAML file (internal to the
// loaders: the service's `controller:` section).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "control/controller_config.hpp"
#include "yaml/failure.hpp"

namespace ssl::config::detail {

// Reads the map `node` into `*out` (fields under `path`, "" at a document root; `line` for a
// node without a position) and records each field's line in `*lines` under its field path
// ("controller.search.depths_m[1]"), so the caller can place validate()'s message (with
// yaml::lineForMessage). Does not validate. `require_allocation` false lets the caller supply
// the allocation (the service's simulator mode takes it from the simulated vehicle): then an
// absent `allocation`, or an empty or absent node, is not an error.
yaml::Fail readController(const YAML::Node& node, const std::string& path, int line,
                          control::ControllerConfig* out, std::map<std::string, int>* lines,
                          bool require_allocation = true);

}  // namespace ssl::config::detail
