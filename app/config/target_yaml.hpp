// Loading a TargetGeometry from its YAML description.
#pragma once

#include <string>

#include "base/result.hpp"
#include "target/target.hpp"

namespace ssl::config {

// Parses and validates a target file. Errors name the file, the line and the field:
// "target.yaml:4: p: must be in (0, 1), got 1.5". The format (data/targets/*.yaml):
//   name: a3-default
//   p: 0.5
//   sheet: {width_m: 0.297, height_m: 0.420, centre_m: [0.0, -0.0509805]}
//   patterns:
//     - {role: large, radius_m: 0.100, centre_m: [0.0, -0.103923]}
//     - {role: small, radius_m: 0.050, centre_m: [-0.090, 0.051962]}
//     - {role: small, radius_m: 0.050, centre_m: [0.090, 0.051962]}
// Unknown keys are refused (a typo must not silently fall back to a default). p, sheet (all
// three fields) and patterns (each with role, radius_m, centre_m) are required; name is
// optional (empty when absent). After parsing, validateTarget()'s rules apply and its message
// is reported at the line of the field it names.
Result<TargetGeometry> loadTargetYaml(const std::string& path);
Result<TargetGeometry> parseTargetYaml(const std::string& text, const std::string& name);

}  // namespace ssl::config
