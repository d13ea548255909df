// auv-homing's configuration file: strict sections, paths resolved, referenced files loaded.
#include "config/service_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "auv_homing/helper_pool.hpp"
#include "config/camera_info_yaml.hpp"
#include "config/camera_model_from_info.hpp"
#include "config/controller_yaml.hpp"
#include "config/extrinsics_reader.hpp"
#include "config/extrinsics_yaml.hpp"
#include "config/target_yaml.hpp"
#include "config/yaml_support.hpp"
#include "drivers/pixel_format.hpp"
#include "sim/io/sim_yaml.hpp"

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

using detail::describe;
using detail::Failure;
using Fail = std::optional<Failure>;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string numberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A map being read: its field path, where it starts and its entries by key.
struct Section {
  std::string path;
  int line = 1;
  detail::Entries e;

  [[nodiscard]] bool has(const std::string& k) const { return e.nodes.count(k) != 0; }
  [[nodiscard]] const YAML::Node& node(const std::string& k) const { return e.nodes.at(k); }
  [[nodiscard]] int lineOf(const std::string& k) const { return e.lines.at(k); }
  [[nodiscard]] std::string field(const std::string& k) const { return join(path, k); }
  [[nodiscard]] Failure bad(const std::string& k, const std::string& message) const {
    return Failure{lineOf(k), field(k) + ": " + message};
  }
};

Fail open(const YAML::Node& node, const std::string& path, int line,
          const std::vector<std::string>& keys, Section* s) {
  s->path = path;
  s->line = detail::lineOf(node, line);
  return detail::entries(node, path, line, keys, &s->e);
}

// A sub-section of `s` (which must have `key`). Its line is the key's: a missing field is
// reported where the section is named, not at its first entry.
Fail open(const Section& s, const std::string& key, const std::vector<std::string>& keys,
          Section* out) {
  if (auto f = open(s.node(key), s.field(key), s.lineOf(key), keys, out)) return f;
  out->line = s.lineOf(key);
  return std::nullopt;
}

// "a list of 3 elements", or describe() for anything else.
std::string shape(const YAML::Node& n) {
  if (n.IsSequence()) return "a list of " + std::to_string(n.size()) + " elements";
  return describe(n);
}

Fail require(const Section& s, const std::vector<std::string>& keys) {
  return detail::requireKeys(s.e, s.path, keys, s.line);
}

// A range check on a number: nullopt or what it must be ("must be > 0").
using Check = std::function<std::optional<std::string>(double)>;

Check positive() {
  return [](double v) -> std::optional<std::string> {
    if (v > 0.0) return std::nullopt;
    return "must be > 0";
  };
}
Check nonNegative() {
  return [](double v) -> std::optional<std::string> {
    if (v >= 0.0) return std::nullopt;
    return "must be >= 0";
  };
}
Check within(double lo, double hi) {
  return [lo, hi](double v) -> std::optional<std::string> {
    if (v >= lo && v <= hi) return std::nullopt;
    return "must be in [" + numberText(lo) + ", " + numberText(hi) + "]";
  };
}

// Each reader does nothing when the key is absent (the default stays).
Fail real(const Section& s, const std::string& k, double* out, const Check& check = {}) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node& n = s.node(k);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    return s.bad(k, "expected a finite number, got " + describe(n));
  }
  if (check) {
    if (auto m = check(v)) return s.bad(k, *m + ", got " + n.Scalar());
  }
  *out = v;
  return std::nullopt;
}

Fail integer(const Section& s, const std::string& k, long long lo, long long hi, long long* out) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node& n = s.node(k);
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    return s.bad(k, "expected an integer, got " + describe(n));
  }
  if (v < lo || v > hi) {
    return s.bad(
        k, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + n.Scalar());
  }
  *out = v;
  return std::nullopt;
}

template <typename T>
Fail integer(const Section& s, const std::string& k, long long lo, long long hi, T* out) {
  auto v = static_cast<long long>(*out);
  if (auto f = integer(s, k, lo, hi, &v)) return f;
  *out = static_cast<T>(v);
  return std::nullopt;
}

Fail boolean(const Section& s, const std::string& k, bool* out) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node& n = s.node(k);
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    return s.bad(k, "expected true or false, got " + describe(n));
  }
  *out = v;
  return std::nullopt;
}

Fail text(const Section& s, const std::string& k, std::string* out, bool allow_empty = false) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node& n = s.node(k);
  if (n.IsNull() && allow_empty) {
    out->clear();
    return std::nullopt;
  }
  if (!n.IsScalar() || (!allow_empty && n.Scalar().empty())) {
    return s.bad(k, "expected a text, got " + describe(n));
  }
  *out = n.Scalar();
  return std::nullopt;
}

template <typename E>
Fail choice(const Section& s, const std::string& k,
            const std::vector<std::pair<std::string, E>>& options, E* out) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node& n = s.node(k);
  std::string names;
  for (const auto& [name, value] : options) {
    names += (names.empty() ? "" : ", ") + name;
    if (n.IsScalar() && n.Scalar() == name) {
      *out = value;
      return std::nullopt;
    }
  }
  return s.bad(k, "expected one of " + names + ", got " + describe(n));
}

// A duration in ms (key "..._ms") into ns, > 0 unless `allow_zero`.
Fail millis(const Section& s, const std::string& k, std::int64_t* out_ns, bool allow_zero = false) {
  double ms = static_cast<double>(*out_ns) / 1e6;
  if (auto f = real(s, k, &ms, allow_zero ? nonNegative() : positive())) return f;
  if (ms > 1e9) return s.bad(k, "must be at most 1e9 ms, got " + s.node(k).Scalar());
  *out_ns = std::llround(ms * 1e6);
  return std::nullopt;
}

// A path relative to the configuration file's directory.
std::string resolve(const std::string& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute() || base_dir.empty()) return path.lexically_normal().string();
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

// A file path key, resolved (empty stays empty).
Fail pathKey(const Section& s, const std::string& k, const std::string& base_dir, std::string* out,
             bool allow_empty = false) {
  std::string raw;
  if (auto f = text(s, k, &raw, allow_empty)) return f;
  if (!s.has(k)) return std::nullopt;
  *out = raw.empty() ? std::string() : resolve(base_dir, raw);
  return std::nullopt;
}

class Loader {
 public:
  Loader(std::string base_dir, ServiceConfig* c) : base_(std::move(base_dir)), c_(c) {}

  Fail root(const YAML::Node& node) {
    Section r;
    const std::vector<std::string> keys = {"hal",        "camera",    "target",  "vision",
                                           "can",        "gpio",      "threads", "tracker",
                                           "controller", "telemetry", "sim"};
    if (auto f = open(node, "", 1, keys, &r)) return f;
    if (auto f = require(r, {"hal"})) return f;
    if (auto f = choice<HalKind>(r, "hal", {{"sim", HalKind::kSim}, {"linux", HalKind::kLinux}},
                                 &c_->hal)) {
      return f;
    }
    const bool linux_hal = c_->hal == HalKind::kLinux;
    if (linux_hal) {
      if (auto f = require(r, {"camera", "target", "can", "gpio", "controller"})) return f;
    } else {
      if (auto f = require(r, {"sim"})) return f;
    }
    // The simulator first: with hal: sim it supplies the defaults of the camera, the target
    // and the allocation.
    if (r.has("sim")) {
      if (auto f = simSection(r)) return f;
    }
    if (auto f = controllerSection(r)) return f;
    if (auto f = cameraSection(r)) return f;
    if (auto f = targetSection(r)) return f;
    if (r.has("vision")) {
      if (auto f = visionSection(r)) return f;
    }
    if (auto f = canSection(r)) return f;
    if (r.has("gpio")) {
      if (auto f = gpioSection(r)) return f;
    }
    if (r.has("threads")) {
      if (auto f = threadsSection(r)) return f;
    }
    if (r.has("tracker")) {
      if (auto f = trackerSection(r)) return f;
    }
    return telemetrySection(r);
  }

 private:
  [[nodiscard]] bool simHal() const { return c_->hal == HalKind::kSim; }
  [[nodiscard]] const sim::SimConfig& simConfig() const { return *c_->sim.config; }

  // ---- sim -------------------------------------------------------------------------------
  Fail simSection(const Section& r) {
    Section s;
    if (auto f = open(r, "sim", {"vehicle", "world", "seed", "realtime", "duration_s"}, &s)) {
      return f;
    }
    SimSection& sim = c_->sim;
    if (simHal()) {
      if (auto f = require(s, {"vehicle", "world"})) return f;
    }
    if (auto f = pathKey(s, "vehicle", base_, &sim.vehicle_path)) return f;
    if (auto f = pathKey(s, "world", base_, &sim.world_path)) return f;
    if (auto f = integer<std::uint64_t>(s, "seed", 0, std::numeric_limits<long long>::max(),
                                        &sim.seed)) {
      return f;
    }
    if (auto f = boolean(s, "realtime", &sim.realtime)) return f;
    if (auto f = real(s, "duration_s", &sim.duration_s, nonNegative())) return f;
    if (!simHal()) return std::nullopt;  // the vehicle does not read the simulator's files
    Result<sim::VehicleConfig> vehicle = sim::io::loadVehicleYaml(sim.vehicle_path);
    if (!vehicle) return s.bad("vehicle", vehicle.error().message);
    Result<sim::WorldConfig> world = sim::io::loadWorldYaml(sim.world_path);
    if (!world) return s.bad("world", world.error().message);
    sim::SimConfig both{std::move(vehicle).value(), std::move(world).value()};
    if (auto e = sim::validateSimConfig(both)) {
      return Failure{s.line, "sim: " + sim.vehicle_path + " with " + sim.world_path + ": " + *e};
    }
    sim.config = std::move(both);
    return std::nullopt;
  }

  // ---- controller ------------------------------------------------------------------------
  Fail controllerSection(const Section& r) {
    control::ControllerConfig& cc = c_->controller;
    std::map<std::string, int> lines;
    const int line = r.has("controller") ? r.lineOf("controller") : 1;
    if (r.has("controller")) {
      // Said here, at the section's line (the reader would say it at its first entry).
      const YAML::Node& node = r.node("controller");
      bool has_allocation = false;
      if (node.IsMap()) {
        for (auto it = node.begin(); it != node.end(); ++it) {
          has_allocation =
              has_allocation || (it->first.IsScalar() && it->first.Scalar() == "allocation");
        }
      }
      if (!simHal() && node.IsMap() && !has_allocation) {
        return Failure{line, "controller.allocation: missing required field"};
      }
      if (auto f = detail::readController(r.node("controller"), "controller", line, &cc, &lines,
                                          !simHal())) {
        return Failure{f->line, f->message};
      }
    }
    if (simHal()) {
      const auto& thrusters = simConfig().vehicle.vehicle.thrusters;
      const int n = static_cast<int>(thrusters.size());
      if (lines.count("allocation") == 0) {
        simAllocation(thrusters, &cc.allocation);
      } else if (cc.allocation.thruster_count != n) {
        return Failure{lines.at("allocation"),
                       "controller.allocation: " + std::to_string(cc.allocation.thruster_count) +
                           " thrusters, but the simulated vehicle (sim.vehicle) has " +
                           std::to_string(n)};
      }
    }
    if (Status s = cc.validate(); !s) {
      const std::string& m = s.error().message;
      return Failure{detail::lineForMessage(lines, m, line), "controller." + m};
    }
    return std::nullopt;
  }

  // The simulated thrusters' allocation: column i is thruster i's wrench at full forward
  // thrust, [F d; r x F d] (d normalised), as controller_yaml.hpp builds it from geometry.
  static void simAllocation(const std::vector<sim::ThrusterParams>& thrusters,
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

  // ---- camera ----------------------------------------------------------------------------
  Fail cameraSection(const Section& r) {
    CameraSection& cam = c_->camera;
    Section s;
    if (r.has("camera")) {
      if (auto f = open(r, "camera",
                        {"device", "bus_info", "width", "height", "frame_rate_hz", "pixel_format",
                         "buffer_count", "exposure_100us", "gain", "calibration", "extrinsics"},
                        &s)) {
        return f;
      }
    } else {
      s.path = "camera";
    }
    drivers::V4l2CameraConfig& dev = cam.device;
    if (!simHal()) {
      if (!s.has("device") && !s.has("bus_info")) {
        return Failure{s.line, "camera.device: missing required field (or camera.bus_info)"};
      }
      if (auto f = require(s, {"width", "height", "calibration", "extrinsics"})) return f;
    }
    if (auto f = text(s, "device", &dev.device_path)) return f;
    if (auto f = text(s, "bus_info", &dev.bus_info)) return f;
    if (auto f = integer(s, "width", 1, 16384, &dev.width)) return f;
    if (auto f = integer(s, "height", 1, 16384, &dev.height)) return f;
    if (auto f = real(s, "frame_rate_hz", &dev.frame_rate_hz, within(0.1, 1000.0))) return f;
    if (auto f = integer(s, "buffer_count", 2, 32, &dev.buffer_count)) return f;
    if (s.has("exposure_100us")) {
      std::int32_t e = 0;
      if (auto f = integer(s, "exposure_100us", 1, 10'000'000, &e)) return f;
      dev.exposure_100us = e;
    }
    if (s.has("gain")) {
      std::int32_t g = 0;
      if (auto f = integer(s, "gain", -1'000'000, 1'000'000, &g)) return f;
      dev.gain = g;
    }
    if (s.has("pixel_format")) {
      if (auto f = pixelFormats(s, &dev.pixel_formats)) return f;
    }
    if (simHal()) {
      // The simulated camera renders at its own size: the configuration must agree.
      const auto& in = simConfig().vehicle.camera.intrinsics;
      for (const auto& [key, want] :
           {std::pair{"width", in.width}, std::pair{"height", in.height}}) {
        const int got = std::string(key) == "width" ? dev.width : dev.height;
        if (s.has(key) && got != want) {
          return s.bad(key, std::to_string(got) +
                                ", but the simulated camera (sim.vehicle) renders " +
                                std::to_string(in.width) + "x" + std::to_string(in.height));
        }
      }
      dev.width = in.width;
      dev.height = in.height;
      dev.frame_rate_hz = simConfig().vehicle.camera.fps;
    }
    if (s.has("calibration")) {
      if (auto f = calibration(s)) return f;
    } else {  // hal: sim (linux requires the key): the simulated camera's ideal pinhole
      const auto& in = simConfig().vehicle.camera.intrinsics;
      auto model = geometry::CameraModel::create({in.width, in.height, in.fx, in.fy, in.cx, in.cy},
                                                 geometry::DistortionModel::kNone, {});
      if (!model) return Failure{s.line, "camera: the simulated camera: " + model.error().message};
      cam.model = std::move(model).value();
    }
    if (s.has("extrinsics")) {
      if (auto f = detail::readExtrinsics(s.node("extrinsics"), "camera.extrinsics",
                                          s.lineOf("extrinsics"), &cam.T_vehicle_cam)) {
        return f;
      }
    } else {  // hal: sim: the simulated camera's mount (sim/sim_camera.hpp's convention)
      const auto& p = simConfig().vehicle.camera;
      cam.T_vehicle_cam.setIdentity();
      cam.T_vehicle_cam.linear() = (Eigen::AngleAxisd(p.heading_rad, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix() *
                                   nominalForwardCamera();
      cam.T_vehicle_cam.translation() = p.position_m;
    }
    return std::nullopt;
  }

  static Fail pixelFormats(const Section& s, std::vector<std::uint32_t>* out) {
    const YAML::Node& n = s.node("pixel_format");
    std::vector<YAML::Node> items;
    if (n.IsScalar()) {
      items.push_back(n);
    } else if (n.IsSequence() && n.size() > 0) {
      for (const auto& item : n) items.push_back(item);
    } else {
      return s.bad(
          "pixel_format",
          "expected a format (GREY, YUYV, MJPEG...) or a list of them, got " + describe(n));
    }
    out->clear();
    for (const YAML::Node& item : items) {
      std::string name = item.IsScalar() ? item.Scalar() : std::string();
      if (name == "MJPEG") name = "MJPG";  // V4L2's fourcc for Motion-JPEG
      const auto fourcc = drivers::parseFourcc(name);
      if (!fourcc || drivers::lumaSource(*fourcc) == drivers::LumaSource::kUnsupported) {
        return Failure{detail::lineOf(item, s.lineOf("pixel_format")),
                       "camera.pixel_format: " + describe(item) +
                           " is not a format the driver reads (GREY, NV12, NV21, NV16, NV61, "
                           "YU12, YV12, 422P, YUYV, YVYU, UYVY, VYUY, MJPEG)"};
      }
      out->push_back(*fourcc);
    }
    return std::nullopt;
  }

  Fail calibration(const Section& s) {
    CameraSection& cam = c_->camera;
    if (auto f = pathKey(s, "calibration", base_, &cam.calibration_path)) return f;
    Result<CameraInfo> info = loadCameraInfoYaml(cam.calibration_path);
    if (!info) return s.bad("calibration", info.error().message);
    const int w = cam.device.width;
    const int h = cam.device.height;
    if (info->image_width != w || info->image_height != h) {
      return s.bad("calibration",
                   cam.calibration_path + " was calibrated at " +
                       std::to_string(info->image_width) + "x" +
                       std::to_string(info->image_height) + ", the camera runs at " +
                       std::to_string(w) + "x" + std::to_string(h) +
                       " (a calibration is not rescaled: calibrate at the size you capture)");
    }
    Result<geometry::CameraModel> model = cameraModelFromInfo(*info, cam.calibration_path);
    if (!model) return s.bad("calibration", model.error().message);
    cam.model = std::move(model).value();
    return std::nullopt;
  }

  // ---- target ----------------------------------------------------------------------------
  Fail targetSection(const Section& r) {
    if (!r.has("target")) {  // hal: sim (linux requires it): what the simulated world shows
      c_->target = simConfig().world.target;
      return std::nullopt;
    }
    std::string value;
    if (auto f = text(r, "target", &value)) return f;
    if (value == "default") {
      c_->target = TargetGeometry::defaultA3();
      c_->target_path.clear();
      return std::nullopt;
    }
    c_->target_path = resolve(base_, value);
    Result<TargetGeometry> t = loadTargetYaml(c_->target_path);
    if (!t) return r.bad("target", t.error().message);
    c_->target = std::move(t).value();
    return std::nullopt;
  }

  // ---- vision ----------------------------------------------------------------------------
  Fail visionSection(const Section& r) {
    Section s;
    if (auto f = open(r, "vision",
                      {"full_frame_every", "roi_size_px", "roi_radius_scale",
                       "min_confidence_for_roi", "drop_repeated_frames", "helper_threads"},
                      &s)) {
      return f;
    }
    VisionSection& v = c_->vision;
    if (auto f = integer(s, "full_frame_every", 1, 1000, &v.full_frame_every)) return f;
    if (auto f = integer(s, "roi_size_px", 16, 4096, &v.roi_size_px)) return f;
    if (auto f = real(s, "roi_radius_scale", &v.roi_radius_scale, within(0.0, 100.0))) return f;
    if (auto f = real(s, "min_confidence_for_roi", &v.min_confidence_for_roi, within(0.0, 1.0))) {
      return f;
    }
    if (auto f =
            integer(s, "helper_threads", 0, service::HelperPool::kMaxHelpers, &v.helper_threads)) {
      return f;
    }
    return boolean(s, "drop_repeated_frames", &v.drop_repeated_frames);
  }

  // ---- can -------------------------------------------------------------------------------
  Fail canSection(const Section& r) {
    CanSection& can = c_->can;
    Section s;
    if (r.has("can")) {
      if (auto f = open(r, "can",
                        {"interface", "node_id", "heartbeat_ms", "receive_buffer_bytes",
                         "bus_off_restart_ms", "thrusters", "imu", "depth", "collision"},
                        &s)) {
        return f;
      }
    } else {
      s.path = "can";
    }
    if (!simHal()) {
      if (auto f = require(s, {"interface", "node_id"})) return f;
    } else {
      can.node.node_id = 1;  // free on the simulated bus (its nodes are 10-12 and 20-27)
    }
    if (auto f = text(s, "interface", &can.bus.interface)) return f;
    if (auto f = integer(s, "node_id", 1, 125, &can.node.node_id)) return f;
    if (auto f = millis(s, "heartbeat_ms", &can.node.heartbeat_period_ns)) return f;
    if (s.has("heartbeat_ms") && can.node.heartbeat_period_ns > 1'000'000'000) {
      return s.bad("heartbeat_ms", "must be at most 1000 (the DroneCAN specification's maximum)");
    }
    if (auto f = integer(s, "receive_buffer_bytes", 0, 1 << 30, &can.bus.receive_buffer_bytes)) {
      return f;
    }
    if (auto f = millis(s, "bus_off_restart_ms", &can.bus.bus_off_restart_ns, true)) return f;

    // Thrusters: one RawCommand entry per allocation column unless told otherwise, and then
    // it must agree.
    const int allocated = c_->controller.allocation.thruster_count;
    can.thrusters.count = static_cast<std::size_t>(allocated);
    if (s.has("thrusters")) {
      if (auto f = thrusters(s, allocated)) return f;
    }
    if (s.has("imu")) {
      Section m;
      if (auto f = open(s, "imu", {"node_id", "use_solution", "use_raw_imu", "check"}, &m))
        return f;
      if (auto f = integer(m, "node_id", 0, 127, &can.imu.node_id)) return f;
      if (auto f = boolean(m, "use_solution", &can.imu.use_solution)) return f;
      if (auto f = boolean(m, "use_raw_imu", &can.imu.use_raw_imu)) return f;
      if (!can.imu.use_solution && !can.imu.use_raw_imu) {
        return Failure{m.line, "can.imu: use_solution and use_raw_imu cannot both be false"};
      }
      if (auto f = rxCheck(m, &can.imu.check)) return f;
    }
    if (s.has("depth")) {
      Section m;
      hal::DepthConfig& d = can.depth;
      if (auto f = open(s, "depth",
                        {"node_id", "water_density_kg_m3", "surface_pressure_pa", "gravity_m_s2",
                         "min_pressure_pa", "max_pressure_pa", "check"},
                        &m)) {
        return f;
      }
      if (auto f = integer(m, "node_id", 0, 127, &d.node_id)) return f;
      if (auto f = real(m, "water_density_kg_m3", &d.water_density_kg_m3, within(900.0, 1100.0))) {
        return f;
      }
      if (auto f = real(m, "surface_pressure_pa", &d.surface_pressure_pa, positive())) return f;
      if (auto f = real(m, "gravity_m_s2", &d.gravity_m_s2, within(9.7, 9.9))) return f;
      if (auto f = real(m, "min_pressure_pa", &d.min_pressure_pa, nonNegative())) return f;
      if (auto f = real(m, "max_pressure_pa", &d.max_pressure_pa, positive())) return f;
      if (!(d.min_pressure_pa < d.max_pressure_pa)) {
        return Failure{m.line, "can.depth: min_pressure_pa must be below max_pressure_pa"};
      }
      if (auto f = rxCheck(m, &d.check)) return f;
    }
    if (s.has("collision")) {
      Section m;
      hal::CollisionConfig& col = can.collision;
      if (auto f =
              open(s, "collision",
                   {"node_id", "key", "contact_v", "release_v", "counts_per_volt", "check"}, &m)) {
        return f;
      }
      if (auto f = integer(m, "node_id", 0, 127, &col.node_id)) return f;
      if (m.has("key")) {
        std::string key;
        if (auto f = text(m, "key", &key)) return f;
        if (key.size() > col.key.size()) {
          return m.bad("key", "at most " + std::to_string(col.key.size()) +
                                  " characters (a single-frame KeyValue), got '" + key + "'");
        }
        col.key.fill('\0');
        std::copy(key.begin(), key.end(), col.key.begin());
      }
      double contact = col.contact_v;
      double release = col.release_v;
      if (auto f = real(m, "contact_v", &contact, positive())) return f;
      if (auto f = real(m, "release_v", &release, nonNegative())) return f;
      if (!(release < contact)) {
        return Failure{m.line, "can.collision: release_v must be below contact_v (hysteresis)"};
      }
      col.contact_v = static_cast<float>(contact);
      col.release_v = static_cast<float>(release);
      if (auto f = real(m, "counts_per_volt", &can.collision_counts_per_volt, positive())) {
        return f;
      }
      if (auto f = rxCheck(m, &col.check)) return f;
    }
    return std::nullopt;
  }

  Fail thrusters(const Section& s, int allocated) {
    Section m;
    hal::ThrustersConfig& t = c_->can.thrusters;
    if (auto f = open(s, "thrusters",
                      {"count", "rate_hz", "send_on_new_setpoint", "priority",
                       "setpoint_timeout_ms", "limit", "reversed", "status_check"},
                      &m)) {
      return f;
    }
    if (auto f = integer(m, "count", 1, 8, &t.count)) return f;
    if (static_cast<int>(t.count) != allocated) {
      return m.bad("count", std::to_string(t.count) + ", but controller.allocation has " +
                                std::to_string(allocated) + " thrusters");
    }
    if (auto f = real(m, "rate_hz", &t.rate_hz, within(50.0, 200.0))) return f;
    if (auto f = boolean(m, "send_on_new_setpoint", &t.send_on_new_setpoint)) return f;
    if (auto f = integer(m, "priority", 0, 31, &t.priority)) return f;
    if (auto f = millis(m, "setpoint_timeout_ms", &t.setpoint_timeout_ns)) return f;
    if (m.has("limit")) {
      const YAML::Node& n = m.node("limit");
      if (!n.IsSequence() || n.size() != t.count) {
        return m.bad("limit", "expected a list of " + std::to_string(t.count) +
                                  " numbers in [0, 1], got " + shape(n));
      }
      for (std::size_t i = 0; i < n.size(); ++i) {
        double v = 0.0;
        if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) ||
            !(v >= 0.0 && v <= 1.0)) {
          return Failure{detail::lineOf(n[i], m.lineOf("limit")),
                         m.field("limit") + "[" + std::to_string(i) + "]: must be in [0, 1], got " +
                             describe(n[i])};
        }
        t.limit[i] = static_cast<float>(v);
      }
    }
    if (m.has("reversed")) {
      const YAML::Node& n = m.node("reversed");
      if (!n.IsSequence() || n.size() != t.count) {
        return m.bad("reversed", "expected a list of " + std::to_string(t.count) +
                                     " true/false, got " + shape(n));
      }
      for (std::size_t i = 0; i < n.size(); ++i) {
        bool v = false;
        if (!n[i].IsScalar() || !YAML::convert<bool>::decode(n[i], v)) {
          return Failure{detail::lineOf(n[i], m.lineOf("reversed")),
                         m.field("reversed") + "[" + std::to_string(i) +
                             "]: expected true or false, got " + describe(n[i])};
        }
        t.reversed[i] = v;
      }
    }
    if (m.has("status_check")) {
      Section c;
      if (auto f = open(m, "status_check", {"period_ms", "timeout_ms", "lag_factor"}, &c)) {
        return f;
      }
      return rxCheckFields(c, &t.status_check);
    }
    return std::nullopt;
  }

  // The optional `check` sub-map of a device: {period_ms, timeout_ms, lag_factor}.
  static Fail rxCheck(const Section& device, hal::RxCheckConfig* out) {
    if (!device.has("check")) return std::nullopt;
    Section c;
    if (auto f = open(device, "check", {"period_ms", "timeout_ms", "lag_factor"}, &c)) return f;
    return rxCheckFields(c, out);
  }

  static Fail rxCheckFields(const Section& c, hal::RxCheckConfig* out) {
    if (auto f = millis(c, "period_ms", &out->expected_period_ns)) return f;
    if (auto f = millis(c, "timeout_ms", &out->timeout_ns)) return f;
    if (auto f = real(c, "lag_factor", &out->lag_factor, within(1.0, 100.0))) return f;
    if (out->timeout_ns < out->expected_period_ns) {
      return Failure{c.line, c.path + ": timeout_ms must be at least period_ms"};
    }
    return std::nullopt;
  }

  // ---- gpio ------------------------------------------------------------------------------
  Fail gpioSection(const Section& r) {
    Section s;
    if (auto f = open(r, "gpio", {"kill_switch", "leak", "lights", "status_led"}, &s)) return f;
    GpioSection& g = c_->gpio;
    if (!simHal()) {
      if (auto f = require(s, {"kill_switch", "leak"})) return f;
    }
    if (s.has("kill_switch")) {
      Section m;
      if (auto f = open(
              s, "kill_switch",
              {"chip", "line", "active_low", "bias", "debounce_ms", "kill_when_active", "latching"},
              &m)) {
        return f;
      }
      KillSwitchSection k;
      if (auto f = gpioLine(m, true, &k.line)) return f;
      if (auto f = boolean(m, "kill_when_active", &k.behaviour.kill_when_active)) return f;
      if (auto f = boolean(m, "latching", &k.behaviour.latching)) return f;
      g.kill_switch = k;
    }
    if (s.has("leak")) {
      Section m;
      if (auto f = open(s, "leak", {"chip", "line", "active_low", "bias", "debounce_ms"}, &m)) {
        return f;
      }
      drivers::GpioLineConfig line;
      if (auto f = gpioLine(m, true, &line)) return f;
      g.leak = line;
    }
    for (const char* name : {"lights", "status_led"}) {
      if (!s.has(name)) continue;
      Section m;
      if (auto f = open(
              s, name,
              {"chip", "line", "active_low", "bias", "initial_on", "blink_on_ms", "blink_off_ms"},
              &m)) {
        return f;
      }
      LightSection l;
      if (auto f = gpioLine(m, false, &l.line)) return f;
      if (auto f = boolean(m, "initial_on", &l.line.initial_active)) return f;
      if (auto f = millis(m, "blink_on_ms", &l.pattern.blink_on_ns)) return f;
      if (auto f = millis(m, "blink_off_ms", &l.pattern.blink_off_ns)) return f;
      (std::string(name) == "lights" ? g.lights : g.status_led) = l;
    }
    return std::nullopt;
  }

  // chip, line (a name, or an offset when it is a number), active_low, bias, debounce_ms.
  static Fail gpioLine(const Section& m, bool input, drivers::GpioLineConfig* out) {
    if (auto f = require(m, {"chip", "line"})) return f;
    if (auto f = text(m, "chip", &out->chip)) return f;
    const YAML::Node& line = m.node("line");
    int offset = -1;
    if (line.IsScalar() && YAML::convert<int>::decode(line, offset)) {
      if (offset < 0 || offset > 65535) {
        return m.bad("line", "an offset must be in 0..65535, got " + line.Scalar());
      }
      out->offset = offset;
      out->line_name.clear();
    } else if (line.IsScalar() && !line.Scalar().empty()) {
      out->line_name = line.Scalar();
      out->offset = -1;
    } else {
      return m.bad("line", "expected a line name or offset, got " + describe(line));
    }
    if (auto f = boolean(m, "active_low", &out->active_low)) return f;
    if (auto f = choice<drivers::GpioBias>(m, "bias",
                                           {{"as_is", drivers::GpioBias::kAsIs},
                                            {"disabled", drivers::GpioBias::kDisabled},
                                            {"pull_up", drivers::GpioBias::kPullUp},
                                            {"pull_down", drivers::GpioBias::kPullDown}},
                                           &out->bias)) {
      return f;
    }
    if (input) {
      if (auto f = millis(m, "debounce_ms", &out->debounce_ns, true)) return f;
    }
    out->consumer = "auv-homing";
    return std::nullopt;
  }

  // ---- threads ---------------------------------------------------------------------------
  Fail threadsSection(const Section& r) {
    Section s;
    if (auto f = open(r, "threads",
                      {"lock_memory", "require_rt", "vision", "vision_helper", "tracker", "control",
                       "can", "telemetry"},
                      &s)) {
      return f;
    }
    ThreadsSection& t = c_->threads;
    if (auto f = boolean(s, "lock_memory", &t.lock_memory)) return f;
    if (auto f = boolean(s, "require_rt", &t.require_rt)) return f;
    for (service::ThreadPolicy* p :
         {&t.vision, &t.vision_helper, &t.tracker, &t.control, &t.can, &t.telemetry}) {
      if (!s.has(p->name)) continue;
      Section m;
      if (auto f = open(s, p->name, {"sched", "priority", "cpu"}, &m)) return f;
      if (auto f = choice<service::SchedPolicy>(
              m, "sched",
              {{"other", service::SchedPolicy::kOther}, {"fifo", service::SchedPolicy::kFifo}},
              &p->sched)) {
        return f;
      }
      if (p->sched == service::SchedPolicy::kFifo) {
        if (!m.has("priority")) {
          return Failure{m.line, m.field("priority") + ": missing required field (sched: fifo)"};
        }
        if (auto f = integer(m, "priority", 1, 99, &p->priority)) return f;
      } else {
        if (auto f = integer(m, "priority", 0, 0, &p->priority)) return f;
      }
      if (auto f = integer(m, "cpu", -1, 1023, &p->cpu)) return f;
    }
    return std::nullopt;
  }

  // ---- tracker ---------------------------------------------------------------------------
  Fail trackerSection(const Section& r) {
    tracking::TrackerConfig& t = c_->tracker;
    struct RealField {
      const char* key;
      double* value;
    };
    struct IntField {
      const char* key;
      int* value;
    };
    const std::vector<RealField> reals = {
        {"pixel_sigma_px", &t.pixel_sigma_px},
        {"radius_log_sigma", &t.radius_log_sigma},
        {"detection_probability", &t.detection_probability},
        {"false_landmarks_per_frame", &t.false_landmarks_per_frame},
        {"role_error_probability", &t.role_error_probability},
        {"min_detectable_radius_px", &t.min_detectable_radius_px},
        {"max_view_angle_rad", &t.max_view_angle_rad},
        {"marginal_detectability", &t.marginal_detectability},
        {"edge_margin_px", &t.edge_margin_px},
        {"target_position_walk_m_per_sqrt_s", &t.target_position_walk_m_per_sqrt_s},
        {"target_manoeuvre_walk_m_per_sqrt_s", &t.target_manoeuvre_walk_m_per_sqrt_s},
        {"target_manoeuvre_fraction", &t.target_manoeuvre_fraction},
        {"target_rotation_walk_rad_per_sqrt_s", &t.target_rotation_walk_rad_per_sqrt_s},
        {"resample_ess_fraction", &t.resample_ess_fraction},
        {"loss_timeout_s", &t.loss_timeout_s},
        {"reinit_fraction", &t.reinit_fraction},
        {"init_range_sigma_fraction", &t.init_range_sigma_fraction},
        {"init_lateral_sigma_rad", &t.init_lateral_sigma_rad},
        {"init_rotation_sigma_rad", &t.init_rotation_sigma_rad},
        {"init_tilt_sigma_rad", &t.init_tilt_sigma_rad},
        {"confidence_relative_sigma", &t.confidence_relative_sigma},
    };
    const std::vector<IntField> ints = {
        {"num_particles", &t.num_particles},
        {"max_landmarks", &t.max_landmarks},
        {"reinit_after_updates", &t.reinit_after_updates},
        {"reinit_min_case", &t.reinit_min_case},
        {"confirm_updates", &t.confirm_updates},
    };
    std::vector<std::string> keys = {"seed"};
    for (const RealField& f : reals) keys.emplace_back(f.key);
    for (const IntField& f : ints) keys.emplace_back(f.key);
    Section s;
    if (auto f = open(r, "tracker", keys, &s)) return f;
    for (const RealField& f : reals) {
      if (auto fail = real(s, f.key, f.value)) return fail;
    }
    // Wide bounds here (what an int holds); validateConfig() says what is sensible.
    for (const IntField& f : ints) {
      if (auto fail = integer(s, f.key, -1'000'000'000, 1'000'000'000, f.value)) return fail;
    }
    if (auto f =
            integer<std::uint64_t>(s, "seed", 0, std::numeric_limits<long long>::max(), &t.seed)) {
      return f;
    }
    if (auto e = tracking::validateConfig(t)) {
      const std::string key = e->substr(0, e->find(':'));
      const int line = s.has(key) ? s.lineOf(key) : s.line;
      return Failure{line, "tracker." + *e};
    }
    return std::nullopt;
  }

  // ---- telemetry -------------------------------------------------------------------------
  Fail telemetrySection(const Section& r) {
    TelemetrySection& t = c_->telemetry;
    t.rate_hz = 1.0 / c_->controller.period_s;
    if (!r.has("telemetry")) return std::nullopt;
    Section s;
    if (auto f = open(r, "telemetry", {"path", "rate_hz"}, &s)) return f;
    if (auto f = pathKey(s, "path", base_, &t.path, true)) return f;
    return real(s, "rate_hz", &t.rate_hz, within(0.01, 1000.0));
  }

  std::string base_;
  ServiceConfig* c_;
};

}  // namespace

Result<ServiceConfig> parseServiceConfig(const std::string& text, const std::string& name,
                                         const std::string& base_dir) {
  ServiceConfig c;
  c.path = name;
  Loader loader(base_dir, &c);
  if (auto err = detail::parseDocument(text, name,
                                       [&](const YAML::Node& root) { return loader.root(root); })) {
    return *err;
  }
  return c;
}

Result<ServiceConfig> loadServiceConfig(const std::string& path) {
  Result<std::string> text = detail::readFile(path);
  if (!text) return text.error();
  // Absolute, so every path in the result is (the service may chdir; logs must say where).
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(std::filesystem::path(path), ec);
  return parseServiceConfig(*text, path, ec ? std::string() : dir.parent_path().string());
}

}  // namespace ssl::config
