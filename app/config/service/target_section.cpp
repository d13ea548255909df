// auv-homing.yaml's `target:`: `default` (the A3 target) or a target file.
#include <utility>

#include "config/service/section_readers.hpp"
#include "config/target_yaml.hpp"

namespace ssl::config::service_sections {

yaml::Fail readTarget(const yaml::Section& root, const Context& ctx, std::string* target_path,
                      TargetGeometry* target) {
  if (!root.has("target")) {  // hal: sim (linux requires it): what the simulated world shows
    *target = ctx.sim->world.target;
    return std::nullopt;
  }
  std::string value;
  if (auto f = root.text("target", &value)) return f;
  if (value == "default") {
    *target = TargetGeometry::defaultA3();
    target_path->clear();
    return std::nullopt;
  }
  *target_path = resolvePath(ctx.base_dir, value);
  Result<TargetGeometry> t = loadTargetYaml(*target_path);
  if (!t) return root.bad("target", t.error().message);
  *target = std::move(t).value();
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
