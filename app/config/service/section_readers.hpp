// The readers of auv-homing.yaml's sections, one per section (internal to ssl::service_config:
// service_config.cpp calls them in order; each .cpp of this folder holds one).
#pragma once

#include <string>

#include "config/service/camera_section.hpp"
#include "config/service/can_section.hpp"
#include "config/service/gpio_section.hpp"
#include "config/service/hal_kind.hpp"
#include "config/service/sim_section.hpp"
#include "config/service/telemetry_section.hpp"
#include "config/service/threads_section.hpp"
#include "config/service/vision_section.hpp"
#include "control/controller_config.hpp"
#include "sim/sim_world.hpp"
#include "target/target.hpp"
#include "tracking/tracker_config.hpp"
#include "yaml/section.hpp"

namespace ssl::config::service_sections {

// What the sections read so far tell the next ones.
struct Context {
  std::string base_dir;  // relative paths are resolved against it
  HalKind hal = HalKind::kSim;
  // The simulated vehicle and world (hal: sim, once `sim` is read; null with hal: linux):
  // the defaults of the camera, the target and the allocation.
  const sim::SimConfig* sim = nullptr;

  [[nodiscard]] bool simHal() const { return hal == HalKind::kSim; }
};

// auv-homing.yaml's style: a wrong value is reported at its key, as written.
inline constexpr yaml::Style kStyle{};

// Each reader takes the document's root section. Those for optional sections are called only
// when their key is there; the others also fill in what an absent section means.

// `sim` (present): its keys; with hal: sim also both files, loaded and checked together.
yaml::Fail readSim(const yaml::Section& root, const Context& ctx, SimSection* out);
// `controller`; with hal: sim, the simulated vehicle's allocation when the file has none.
yaml::Fail readController(const yaml::Section& root, const Context& ctx,
                          control::ControllerConfig* out);
// `camera`: the device, the calibration and model, the extrinsics (hal: sim: the simulated
// camera's size, model and mount where the file says nothing).
yaml::Fail readCamera(const yaml::Section& root, const Context& ctx, CameraSection* out);
// `target`: default, or a file (hal: sim and absent: the simulated world's target).
yaml::Fail readTarget(const yaml::Section& root, const Context& ctx, std::string* target_path,
                      TargetGeometry* target);
// `vision` (present).
yaml::Fail readVision(const yaml::Section& root, VisionSection* out);
// `can`; the thruster count follows the allocation's `allocated` thrusters unless given.
yaml::Fail readCan(const yaml::Section& root, const Context& ctx, int allocated, CanSection* out);
// `gpio` (present).
yaml::Fail readGpio(const yaml::Section& root, const Context& ctx, GpioSection* out);
// `threads` (present).
yaml::Fail readThreads(const yaml::Section& root, ThreadsSection* out);
// `tracker` (present), then tracking::validateConfig().
yaml::Fail readTracker(const yaml::Section& root, tracking::TrackerConfig* out);
// `telemetry`; the rate defaults to the controller's (1 / `period_s`).
yaml::Fail readTelemetry(const yaml::Section& root, const Context& ctx, double period_s,
                         TelemetrySection* out);

// A path relative to the configuration file's directory `base_dir`, normalised.
std::string resolvePath(const std::string& base_dir, const std::string& path);
// The path at `key` of `s`, resolved (absent: *out unchanged; empty, when allowed: "").
yaml::Fail readPath(const yaml::Section& s, const std::string& key, const std::string& base_dir,
                    std::string* out, bool allow_empty = false);

}  // namespace ssl::config::service_sections
