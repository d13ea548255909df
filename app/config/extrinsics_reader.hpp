// Reading camera extrinsics from a map inside a larger YAML file (internal to the loaders).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <string>

#include "yaml/failure.hpp"

namespace ssl::config::detail {

// The extrinsics (see extrinsics_yaml.hpp for the keys and frames) of the map `node` at field
// path `path` ("" for the document root), `line` being where it starts when yaml-cpp has no
// position for it.
yaml::Fail readExtrinsics(const YAML::Node& node, const std::string& path, int line,
                          Eigen::Isometry3d* out);

}  // namespace ssl::config::detail
