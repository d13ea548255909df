// auv-homing's configuration file: the document's sections in order (service/*.cpp reads each),
// paths resolved against the file's directory.
#include "config/service_config.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include "config/service/section_readers.hpp"
#include "yaml/document.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::config {

const char* halName(HalKind hal) { return hal == HalKind::kLinux ? "linux" : "sim"; }

std::vector<InputFile> inputFiles(const ServiceConfig& c) {
  std::vector<InputFile> files;
  if (!c.path.empty()) files.push_back({"", c.path});
  if (!c.camera.calibration_path.empty()) {
    files.push_back({"camera.calibration", c.camera.calibration_path});
  }
  if (!c.target_path.empty()) files.push_back({"target", c.target_path});
  if (c.hal == HalKind::kSim && c.sim.config) {
    files.push_back({"sim.vehicle", c.sim.vehicle_path});
    files.push_back({"sim.world", c.sim.world_path});
    for (const std::string& f : c.sim.config->world.files) files.push_back({"sim.world", f});
  }
  return files;
}

namespace {

namespace sections = service_sections;

yaml::Fail readDocument(const YAML::Node& node, const std::string& base_dir, ServiceConfig* c) {
  yaml::Section r;
  if (auto f = yaml::Section::open(node, "", 1,
                                   {"hal", "camera", "target", "vision", "can", "gpio", "threads",
                                    "tracker", "controller", "telemetry", "sim"},
                                   &r, sections::kStyle)) {
    return f;
  }
  if (auto f = r.require({"hal"})) return f;
  if (auto f =
          r.choice<HalKind>("hal", {{"sim", HalKind::kSim}, {"linux", HalKind::kLinux}}, &c->hal)) {
    return f;
  }
  sections::Context ctx{base_dir, c->hal, nullptr};
  if (!ctx.simHal()) {
    if (auto f = r.require({"camera", "target", "can", "gpio", "controller"})) return f;
  } else {
    if (auto f = r.require({"sim"})) return f;
  }
  // The simulator first: with hal: sim it supplies the defaults of the camera, the target and
  // the allocation.
  if (r.has("sim")) {
    if (auto f = sections::readSim(r, ctx, &c->sim)) return f;
  }
  if (ctx.simHal()) ctx.sim = &*c->sim.config;
  if (auto f = sections::readController(r, ctx, &c->controller)) return f;
  if (auto f = sections::readCamera(r, ctx, &c->camera)) return f;
  if (auto f = sections::readTarget(r, ctx, &c->target_path, &c->target)) return f;
  c->target_from_sim = ctx.simHal() && !r.has("target");
  if (r.has("vision")) {
    if (auto f = sections::readVision(r, &c->vision)) return f;
  }
  if (auto f = sections::readCan(r, ctx, c->controller.allocation.thruster_count, &c->can)) {
    return f;
  }
  if (r.has("gpio")) {
    if (auto f = sections::readGpio(r, ctx, &c->gpio)) return f;
  }
  if (r.has("threads")) {
    if (auto f = sections::readThreads(r, &c->threads)) return f;
  }
  if (r.has("tracker")) {
    if (auto f = sections::readTracker(r, &c->tracker)) return f;
  }
  return sections::readTelemetry(r, ctx, c->controller.period_s, &c->telemetry);
}

}  // namespace

Result<ServiceConfig> parseServiceConfig(const std::string& text, const std::string& name,
                                         const std::string& base_dir) {
  ServiceConfig c;
  c.path = name;
  if (auto err = yaml::parseDocument(
          text, name, [&](const YAML::Node& root) { return readDocument(root, base_dir, &c); })) {
    return *err;
  }
  return c;
}

Result<ServiceConfig> loadServiceConfig(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  // Absolute, so every path in the result is (the service may chdir; logs must say where).
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(std::filesystem::path(path), ec);
  Result<ServiceConfig> c =
      parseServiceConfig(*text, path, ec ? std::string() : dir.parent_path().string());
  if (!c || c->can.params_file.empty()) return c;
  Result<TuningValues> tuning = readTuningFile(c->can.params_file, c->controller);
  if (!tuning) return tuning.error().withContext(path + ": can.params_file");
  c->tuning = *tuning;
  return c;
}

}  // namespace ssl::config
