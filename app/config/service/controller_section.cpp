// auv-homing.yaml's `controller:` (config/controller_yaml.hpp's format); with hal: sim the
// allocation defaults to the simulated vehicle's thrusters.
#include <map>
#include <string>
#include <vector>

#include "config/controller_reader.hpp"
#include "config/service/section_readers.hpp"
#include "yaml/document.hpp"

namespace ssl::config::service_sections {
namespace {

// The simulated thrusters' allocation: column i is thruster i's wrench at full forward
// thrust, [F d; r x F d] (d normalised), as controller_yaml.hpp builds it from geometry.
void simAllocation(const std::vector<sim::ThrusterParams>& thrusters,
                   control::AllocationConfig* a) {
  a->thruster_count = static_cast<int>(thrusters.size());
  a->matrix.setZero();
  for (std::size_t i = 0; i < thrusters.size(); ++i) {
    const sim::ThrusterParams& t = thrusters[i];
    const Eigen::Vector3d force = t.max_forward_n * t.direction.normalized();
    const auto col = static_cast<Eigen::Index>(i);
    a->matrix.block<3, 1>(0, col) = force;
    a->matrix.block<3, 1>(3, col) = t.position_m.cross(force);
  }
}

}  // namespace

yaml::Fail readController(const yaml::Section& root, const Context& ctx,
                          control::ControllerConfig* out) {
  // Field path ("controller.search.depths_m[1]") -> line, to place validate()'s message.
  std::map<std::string, int> lines;
  const int line = root.has("controller") ? root.keyLine("controller") : 1;
  if (root.has("controller")) {
    // Said here, at the section's line (the reader would say it at its first entry).
    const YAML::Node& node = root.node("controller");
    bool has_allocation = false;
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        has_allocation =
            has_allocation || (it->first.IsScalar() && it->first.Scalar() == "allocation");
      }
    }
    if (!ctx.simHal() && node.IsMap() && !has_allocation) {
      return yaml::Failure{line, "controller.allocation: missing required field"};
    }
    if (auto f = detail::readController(node, "controller", line, out, &lines, !ctx.simHal())) {
      return f;
    }
  }
  if (ctx.simHal()) {
    const auto& thrusters = ctx.sim->vehicle.vehicle.thrusters;
    const int n = static_cast<int>(thrusters.size());
    if (lines.count("controller.allocation") == 0) {
      simAllocation(thrusters, &out->allocation);
    } else if (out->allocation.thruster_count != n) {
      return yaml::Failure{
          lines.at("controller.allocation"),
          "controller.allocation: " + std::to_string(out->allocation.thruster_count) +
              " thrusters, but the simulated vehicle (sim.vehicle) has " + std::to_string(n)};
    }
  }
  if (Status s = out->validate(); !s) {
    const std::string m = "controller." + s.error().message;
    return yaml::Failure{yaml::lineForMessage(lines, m, line), m};
  }
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
