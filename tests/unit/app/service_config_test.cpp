// Tests of auv-homing's configuration file: the shipped files, defaults, paths, every refusal.
#include "config/service_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "drivers/pixel_format.hpp"
#include "yaml/read_file.hpp"

namespace ssl::config {
namespace {

namespace fs = std::filesystem;

const std::string kConfigDir = std::string(SSL_SOURCE_DIR) + "/config";
const std::string kDataDir = std::string(SSL_SOURCE_DIR) + "/data";

// The sections of a minimal valid hal: linux file, each replaceable by a case.
const std::map<std::string, std::string> kLinuxSections = {
    {"camera",
     "camera:\n"
     "  device: /dev/video0\n"
     "  width: 640\n"
     "  height: 480\n"
     "  calibration: ../data/cameras/default-640x480.yaml\n"
     "  extrinsics: {translation_m: [0.6, 0.0, -0.05]}\n"},
    {"target", "target: default\n"},
    {"can", "can: {interface: can0, node_id: 1}\n"},
    {"gpio",
     "gpio:\n"
     "  kill_switch: {chip: gpiochip0, line: 17}\n"
     "  leak: {chip: gpiochip0, line: LEAK}\n"},
    {"controller",
     "controller:\n"
     "  allocation:\n"
     "    thrusters:\n"
     "      - {position_m: [-0.45, -0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}\n"
     "      - {position_m: [-0.45, 0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}\n"
     "      - {position_m: [0.0, -0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}\n"
     "      - {position_m: [0.0, 0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}\n"
     "      - {position_m: [0.05, 0.0, 0.0], direction: [0, 1, 0], max_thrust_n: 10.0}\n"},
};

// A hal: linux document: the minimal sections, some replaced ("" removes one), then `extra`.
std::string linuxDoc(const std::map<std::string, std::string>& replace = {},
                     const std::string& extra = "") {
  std::string doc = "hal: linux\n";
  for (const char* name : {"camera", "target", "can", "gpio", "controller"}) {
    const auto it = replace.find(name);
    doc += it != replace.end() ? it->second : kLinuxSections.at(name);
  }
  return doc + extra;
}

std::string simDoc(const std::string& extra = "") {
  return "hal: sim\n"
         "sim:\n"
         "  vehicle: ../sim/config/starbug.yaml\n"
         "  world: ../sim/config/tank.yaml\n" +
         extra;
}

Result<ServiceConfig> parse(const std::string& doc) {
  return parseServiceConfig(doc, "svc.yaml", kConfigDir);
}

// ---- The shipped files ----------------------------------------------------------------------

TEST(ServiceConfig, TheSimulatorFileLoads) {
  const auto r = loadServiceConfig(kConfigDir + "/auv-homing.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ServiceConfig& c = *r;
  EXPECT_EQ(c.hal, HalKind::kSim);
  ASSERT_TRUE(c.sim.config.has_value());
  EXPECT_EQ(c.sim.vehicle_path,
            fs::path(SSL_SOURCE_DIR "/sim/config/starbug.yaml").lexically_normal());
  EXPECT_EQ(c.sim.config->vehicle.vehicle.thrusters.size(), 5U);
  // The service's own calibration, mount and allocation (issue 16), the Starbug's nominal
  // values: the same as the simulated vehicle's file. The target is the world's.
  EXPECT_EQ(c.controller.allocation.thruster_count, 5);
  EXPECT_EQ(c.can.thrusters.count, 5U);
  ASSERT_TRUE(c.camera.model.has_value());
  EXPECT_EQ(c.camera.device.width, c.sim.config->vehicle.camera.intrinsics.width);
  EXPECT_EQ(c.camera.calibration_path, kDataDir + "/cameras/default-640x480.yaml");
  EXPECT_DOUBLE_EQ(c.camera.model->intrinsics().fx, c.sim.config->vehicle.camera.intrinsics.fx);
  EXPECT_DOUBLE_EQ(c.camera.model->intrinsics().cx, c.sim.config->vehicle.camera.intrinsics.cx);
  EXPECT_LT((c.camera.T_vehicle_cam.translation() - c.sim.config->vehicle.camera.position_m).norm(),
            1e-12);
  for (int i = 0; i < 5; ++i) {
    const sim::ThrusterParams& t =
        c.sim.config->vehicle.vehicle.thrusters[static_cast<std::size_t>(i)];
    EXPECT_LT(
        (c.controller.allocation.matrix.col(i).head<3>() - t.max_forward_n * t.direction).norm(),
        1e-9)
        << "thruster " << i;
  }
  EXPECT_TRUE(c.target_from_sim);
  EXPECT_EQ(c.target.patterns.size(), c.sim.config->world.target.patterns.size());
  EXPECT_EQ(c.can.node.node_id, 1);
  EXPECT_EQ(c.can.imu.node_id, 10);
  EXPECT_DOUBLE_EQ(c.can.depth.water_density_kg_m3, 1000.0);
  EXPECT_FALSE(c.threads.lock_memory);
  EXPECT_EQ(c.threads.vision.sched, auv_homing::SchedPolicy::kOther);
  EXPECT_DOUBLE_EQ(c.controller.home.standoff_m, 2.0);
  EXPECT_EQ(c.vision.arithmetic, detect::Arithmetic::kFloat);
  EXPECT_DOUBLE_EQ(c.telemetry.rate_hz, 20.0);
  EXPECT_TRUE(fs::path(c.telemetry.path).is_absolute()) << c.telemetry.path;
}

TEST(ServiceConfig, TheVehicleFileLoads) {
  const auto r = loadServiceConfig(kConfigDir + "/auv-homing-vehicle.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ServiceConfig& c = *r;
  EXPECT_EQ(c.hal, HalKind::kLinux);
  EXPECT_FALSE(c.sim.config.has_value());
  EXPECT_EQ(c.camera.device.device_path, "/dev/video0");
  EXPECT_EQ(c.camera.device.width, 640);
  EXPECT_DOUBLE_EQ(c.camera.device.frame_rate_hz, 20.0);
  ASSERT_EQ(c.camera.device.pixel_formats.size(), 3U);
  EXPECT_EQ(drivers::fourccText(c.camera.device.pixel_formats[0]), "GREY");
  EXPECT_EQ(drivers::fourccText(c.camera.device.pixel_formats[2]), "MJPG");
  EXPECT_EQ(c.camera.calibration_path, kDataDir + "/cameras/default-640x480.yaml");
  ASSERT_TRUE(c.camera.model.has_value());
  EXPECT_DOUBLE_EQ(c.camera.model->intrinsics().fx, 500.0);
  // The nominal forward mount: the optical axis (camera z) along the vehicle's x.
  EXPECT_LT((c.camera.T_vehicle_cam.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX())
                .norm(),
            1e-12);
  EXPECT_EQ(c.target_path, kDataDir + "/targets/a3-default.yaml");
  EXPECT_EQ(c.vision.helper_threads, 1);
  EXPECT_EQ(c.vision.arithmetic, detect::Arithmetic::kFloat);
  EXPECT_EQ(c.threads.vision_helper.sched, auv_homing::SchedPolicy::kFifo);
  EXPECT_EQ(c.threads.vision_helper.cpu, 3);
  EXPECT_EQ(c.can.bus.interface, "can0");
  EXPECT_EQ(c.can.node.node_id, 1);
  EXPECT_EQ(c.can.thrusters.count, 5U);
  EXPECT_FLOAT_EQ(c.can.thrusters.limit[4], 0.8F);
  EXPECT_TRUE(c.can.thrusters.reversed[3]);
  EXPECT_EQ(c.can.imu.check.expected_period_ns, 10'000'000);
  EXPECT_DOUBLE_EQ(c.can.depth.water_density_kg_m3, 1025.0);
  EXPECT_EQ(std::string(c.can.collision.key.data()), "col");
  ASSERT_TRUE(c.gpio.kill_switch.has_value());
  EXPECT_EQ(c.gpio.kill_switch->line.chip, "gpiochip0");
  EXPECT_EQ(c.gpio.kill_switch->line.offset, 17);
  EXPECT_TRUE(c.gpio.kill_switch->line.active_low);
  EXPECT_EQ(c.gpio.kill_switch->line.bias, drivers::GpioBias::kPullUp);
  EXPECT_EQ(c.gpio.kill_switch->line.debounce_ns, 20'000'000);
  ASSERT_TRUE(c.gpio.leak.has_value());
  ASSERT_TRUE(c.gpio.status_led.has_value());
  EXPECT_EQ(c.gpio.status_led->pattern.blink_on_ns, 250'000'000);
  EXPECT_EQ(c.threads.can.sched, auv_homing::SchedPolicy::kFifo);
  EXPECT_EQ(c.threads.can.priority, 80);
  EXPECT_EQ(c.threads.can.cpu, 1);
  EXPECT_EQ(c.threads.can.name, "can");
  EXPECT_EQ(c.threads.telemetry.sched, auv_homing::SchedPolicy::kOther);
  EXPECT_TRUE(c.threads.lock_memory);
  EXPECT_TRUE(c.threads.require_rt);
  EXPECT_EQ(c.controller.allocation.thruster_count, 5);
  EXPECT_DOUBLE_EQ(c.controller.failsafe.mission_time_limit_s, 1800.0);
  EXPECT_EQ(c.telemetry.path, "/var/log/auv-homing/telemetry-%Y%m%d-%H%M%S.csv");
}

// ---- Defaults -------------------------------------------------------------------------------

TEST(ServiceConfig, AbsentSectionsTakeTheirDefaults) {
  const auto r = parse(linuxDoc());
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ServiceConfig& c = *r;
  EXPECT_EQ(c.vision.full_frame_every, 10);
  EXPECT_EQ(c.vision.roi_size_px, 100);
  EXPECT_DOUBLE_EQ(c.vision.roi_radius_scale, 3.0);
  EXPECT_EQ(c.vision.helper_threads, 0);
  EXPECT_EQ(c.vision.arithmetic, detect::Arithmetic::kAuto);
  EXPECT_EQ(c.threads.vision_helper.sched, auv_homing::SchedPolicy::kOther);
  EXPECT_EQ(c.tracker.num_particles, tracking::TrackerConfig{}.num_particles);
  EXPECT_DOUBLE_EQ(c.tracker.pixel_sigma_px, tracking::TrackerConfig{}.pixel_sigma_px);
  EXPECT_EQ(c.threads.vision.sched, auv_homing::SchedPolicy::kOther);
  EXPECT_EQ(c.threads.vision.cpu, -1);
  EXPECT_TRUE(c.threads.lock_memory);
  EXPECT_FALSE(c.threads.require_rt);
  // The telemetry rate is the controller's.
  EXPECT_DOUBLE_EQ(c.telemetry.rate_hz, 1.0 / c.controller.period_s);
  EXPECT_TRUE(c.telemetry.path.empty());
  // target: default
  EXPECT_TRUE(c.target_path.empty());
  EXPECT_EQ(c.target.patterns.size(), TargetGeometry::defaultA3().patterns.size());
  // can.thrusters.count follows the allocation; the devices keep hal/'s defaults.
  EXPECT_EQ(c.can.thrusters.count, 5U);
  EXPECT_DOUBLE_EQ(c.can.depth.water_density_kg_m3, hal::DepthConfig{}.water_density_kg_m3);
  EXPECT_EQ(c.gpio.leak->line_name, "LEAK");  // a name...
  EXPECT_EQ(c.gpio.leak->offset, -1);
  EXPECT_EQ(c.gpio.kill_switch->line.offset, 17);  // ...or an offset
  EXPECT_TRUE(c.gpio.kill_switch->line.line_name.empty());
  EXPECT_FALSE(c.gpio.lights.has_value());
}

// Each of vision.arithmetic's names (that it reaches the detector: service_params_test.cpp).
TEST(ServiceConfig, EveryArithmeticIsRead) {
  for (const auto& [name, want] : std::vector<std::pair<std::string, detect::Arithmetic>>{
           {"float", detect::Arithmetic::kFloat},
           {"int16", detect::Arithmetic::kInt16},
           {"auto", detect::Arithmetic::kAuto}}) {
    const auto r = parse(linuxDoc({}, "vision:\n  arithmetic: " + name + "\n"));
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    EXPECT_EQ(r->vision.arithmetic, want) << name;
  }
}

TEST(ServiceConfig, EveryTrackerFieldIsRead) {
  const auto r = parse(linuxDoc({},
                                "tracker:\n"
                                "  num_particles: 500\n"
                                "  seed: 42\n"
                                "  pixel_sigma_px: 2.5\n"
                                "  max_landmarks: 8\n"
                                "  loss_timeout_s: 4.0\n"
                                "  init_tilt_sigma_rad: 0.2\n"
                                "  confidence_relative_sigma: 0.1\n"
                                "  outline_sigma: 0.05\n"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_DOUBLE_EQ(r->tracker.outline_sigma, 0.05);  // the default is 0 (off)
  EXPECT_EQ(r->tracker.num_particles, 500);
  EXPECT_EQ(r->tracker.seed, 42U);
  EXPECT_DOUBLE_EQ(r->tracker.pixel_sigma_px, 2.5);
  EXPECT_EQ(r->tracker.max_landmarks, 8);
  EXPECT_DOUBLE_EQ(r->tracker.loss_timeout_s, 4.0);
  EXPECT_DOUBLE_EQ(r->tracker.init_tilt_sigma_rad, 0.2);
  EXPECT_DOUBLE_EQ(r->tracker.confidence_relative_sigma, 0.1);
}

TEST(ServiceConfig, BusInfoReplacesTheDevicePath) {
  auto sections = kLinuxSections;
  std::string cam = sections["camera"];
  cam.replace(cam.find("  device: /dev/video0\n"), 22, "  bus_info: usb-0000:00:14.0-1\n");
  const auto r = parse(linuxDoc({{"camera", cam + "  pixel_format: MJPEG\n"}}));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->camera.device.bus_info, "usb-0000:00:14.0-1");
  ASSERT_EQ(r->camera.device.pixel_formats.size(), 1U);
  EXPECT_EQ(drivers::fourccText(r->camera.device.pixel_formats[0]), "MJPG");
}

// ---- Paths ----------------------------------------------------------------------------------

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("ssl-service-config-" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  void write(const std::string& rel, const std::string& text) const {
    fs::create_directories((path_ / rel).parent_path());
    std::ofstream(path_ / rel) << text;
  }

 private:
  fs::path path_;
};

TEST(ServiceConfig, RelativePathsAreRelativeToTheFilesFolder) {
  TempDir dir("paths");
  fs::copy_file(kDataDir + "/cameras/default-640x480.yaml", dir.path() / "cal.yaml");
  fs::create_directories(dir.path() / "site" / "targets");
  fs::copy_file(kDataDir + "/targets/a1-long-range.yaml",
                dir.path() / "site" / "targets" / "t.yaml");
  auto sections = kLinuxSections;
  std::string cam = sections["camera"];
  cam.replace(cam.find("../data/cameras/default-640x480.yaml"),
              std::string("../data/cameras/default-640x480.yaml").size(), "../cal.yaml");
  dir.write("site/svc.yaml", linuxDoc({{"camera", cam}, {"target", "target: targets/t.yaml\n"}},
                                      "telemetry: {path: logs/t-%Y.csv}\n"));
  // Loaded through a path relative to the working directory, from somewhere else.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path().parent_path());
  const auto r = loadServiceConfig(dir.path().filename() / "site" / "svc.yaml");
  fs::current_path(cwd);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->camera.calibration_path, (dir.path() / "cal.yaml").string());
  EXPECT_EQ(r->target_path, (dir.path() / "site" / "targets" / "t.yaml").string());
  EXPECT_EQ(r->telemetry.path, (dir.path() / "site" / "logs" / "t-%Y.csv").string());
  EXPECT_EQ(r->target.name, "a1-long-range");
  // Absolute paths are kept as they are.
  const auto abs =
      parse(linuxDoc({{"target", "target: " + kDataDir + "/targets/a3-default.yaml\n"}}));
  ASSERT_TRUE(abs.ok()) << abs.error().message;
  EXPECT_EQ(abs->target_path, kDataDir + "/targets/a3-default.yaml");
}

// ---- Refusals -------------------------------------------------------------------------------

// A document with the offending line marked "#<" and the message expected there (a prefix of
// what follows "svc.yaml:LINE: "). Without a marker the line expected is 1.
struct Refusal {
  const char* what;
  std::string doc;
  std::string message;
};

int markedLine(const std::string& doc) {
  const std::size_t at = doc.find("#<");
  if (at == std::string::npos) return 1;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += doc[i] == '\n' ? 1 : 0;
  return line;
}

std::string replaced(const std::string& section, const std::string& from, const std::string& to) {
  std::string s = kLinuxSections.at(section);
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::vector<Refusal> refusals() {
  const std::string cal = kDataDir + "/cameras/default-640x480.yaml";
  const std::string cfg = fs::path(kConfigDir).lexically_normal().string();
  return {
      // root
      {"no hal", "camera: {}\n", "hal: missing required field"},
      {"bad hal", "hal: windows #<\n", "hal: expected one of sim, linux, got 'windows'"},
      {"unknown section", linuxDoc({}, "bogus: 1 #<\n"),
       "bogus: unknown key (expected one of: hal, camera, target, vision, can, gpio, threads, "
       "tracker, controller, telemetry, sim)"},
      {"duplicate section", linuxDoc({}, "vision: {}\nvision: {} #<\n"), "vision: duplicate key"},
      {"linux without camera", linuxDoc({{"camera", ""}}), "camera: missing required field"},
      {"linux without gpio", linuxDoc({{"gpio", ""}}), "gpio: missing required field"},
      {"linux without controller", linuxDoc({{"controller", ""}}),
       "controller: missing required field"},
      {"not yaml", "hal: linux\nvision: x: y #<\ncan: 1\n", "YAML syntax error: illegal map value"},
      // camera
      {"camera without device", linuxDoc({{"camera", "camera: #<\n  width: 640\n  height: 480\n"}}),
       "camera.device: missing required field (or camera.bus_info)"},
      {"camera without calibration",
       linuxDoc({{"camera",
                  "camera: #<\n  device: /dev/video0\n  width: 640\n  height: 480\n"
                  "  extrinsics: {translation_m: [0, 0, 0]}\n"}}),
       "camera.calibration: missing required field"},
      {"camera unknown key", linuxDoc({{"camera", kLinuxSections.at("camera") + "  fps: 20 #<\n"}}),
       "camera.fps: unknown key (expected one of: device, bus_info, width"},
      {"camera width", linuxDoc({{"camera", replaced("camera", "width: 640", "width: -5 #<")}}),
       "camera.width: must be in 1..16384, got -5"},
      {"camera frame rate",
       linuxDoc({{"camera", kLinuxSections.at("camera") + "  frame_rate_hz: 0 #<\n"}}),
       "camera.frame_rate_hz: must be in [0.1, 1000], got 0"},
      {"camera buffers",
       linuxDoc({{"camera", kLinuxSections.at("camera") + "  buffer_count: 1 #<\n"}}),
       "camera.buffer_count: must be in 2..32, got 1"},
      {"camera pixel format",
       linuxDoc({{"camera", kLinuxSections.at("camera") + "  pixel_format: [GREY, RGB3] #<\n"}}),
       "camera.pixel_format: 'RGB3' is not a format the driver reads"},
      {"camera calibration missing",
       linuxDoc({{"camera", replaced("camera", "calibration: ../data/cameras/default-640x480.yaml",
                                     "calibration: nope.yaml #<")}}),
       "camera.calibration: " + cfg + "/nope.yaml: cannot open"},
      {"calibration size mismatch",
       linuxDoc({{"camera",
                  "camera:\n  device: /dev/video0\n  width: 1280\n  height: 720\n"
                  "  calibration: ../data/cameras/default-640x480.yaml #<\n"
                  "  extrinsics: {translation_m: [0.6, 0.0, -0.05]}\n"}}),
       "camera.calibration: " + cal +
           " was calibrated at 640x480, the camera runs at 1280x720 (a "
           "calibration is not rescaled"},
      {"calibration file broken", "", ""},  // filled in by the test (needs a temporary file)
      {"camera extrinsics",
       linuxDoc({{"camera", replaced("camera", "translation_m: [0.6, 0.0, -0.05]}",
                                     "translation_m: [0.6, 0.0]} #<")}}),
       "camera.extrinsics.translation_m: expected a list of 3 numbers"},
      // target
      {"target missing", linuxDoc({{"target", "target: nope.yaml #<\n"}}),
       "target: " + cfg + "/nope.yaml: cannot open"},
      {"target not text", linuxDoc({{"target", "target: [a] #<\n"}}),
       "target: expected a text, got a list"},
      // vision
      {"vision full frames", linuxDoc({}, "vision:\n  full_frame_every: 0 #<\n"),
       "vision.full_frame_every: must be in 1..1000, got 0"},
      {"vision roi", linuxDoc({}, "vision:\n  roi_size_px: 8 #<\n"),
       "vision.roi_size_px: must be in 16..4096, got 8"},
      {"vision confidence", linuxDoc({}, "vision:\n  min_confidence_for_roi: 2 #<\n"),
       "vision.min_confidence_for_roi: must be in [0, 1], got 2"},
      {"vision helpers", linuxDoc({}, "vision:\n  helper_threads: 8 #<\n"),
       "vision.helper_threads: must be in 0..7, got 8"},
      {"vision arithmetic", linuxDoc({}, "vision:\n  arithmetic: double #<\n"),
       "vision.arithmetic: expected one of float, int16, auto"},
      {"vision typo", linuxDoc({}, "vision:\n  roi_size: 100 #<\n"),
       "vision.roi_size: unknown key (expected one of: full_frame_every, roi_size_px"},
      // can
      {"can without interface", linuxDoc({{"can", "can: {node_id: 1} #<\n"}}),
       "can.interface: missing required field"},
      {"can node id", linuxDoc({{"can", "can:\n  interface: can0\n  node_id: 200 #<\n"}}),
       "can.node_id: must be in 1..125, got 200"},
      {"can heartbeat",
       linuxDoc({{"can", "can:\n  interface: can0\n  node_id: 1\n  heartbeat_ms: 2000 #<\n"}}),
       "can.heartbeat_ms: must be at most 1000"},
      {"thruster count",
       linuxDoc(
           {{"can", "can:\n  interface: can0\n  node_id: 1\n  thrusters:\n    count: 4 #<\n"}}),
       "can.thrusters.count: 4, but controller.allocation has 5 thrusters"},
      {"thruster rate",
       linuxDoc(
           {{"can", "can:\n  interface: can0\n  node_id: 1\n  thrusters:\n    rate_hz: 500 #<\n"}}),
       "can.thrusters.rate_hz: must be in [50, 200], got 500"},
      {"thruster limit",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  thrusters:\n"
                  "    limit: [1, 1.5, 1, 1, 1] #<\n"}}),
       "can.thrusters.limit[1]: must be in [0, 1], got '1.5'"},
      {"thruster reversed",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  thrusters:\n"
                  "    reversed: [true, false] #<\n"}}),
       "can.thrusters.reversed: expected a list of 5 true/false, got a list of 2 elements"},
      {"imu node",
       linuxDoc({{"can", "can:\n  interface: can0\n  node_id: 1\n  imu:\n    node_id: 128 #<\n"}}),
       "can.imu.node_id: must be in 0..127, got 128"},
      {"imu check",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  imu:\n"
                  "    check: {period_ms: 10, timeout_ms: 5} #<\n"}}),
       "can.imu.check: timeout_ms must be at least period_ms"},
      {"depth density",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  depth:\n"
                  "    water_density_kg_m3: 2000 #<\n"}}),
       "can.depth.water_density_kg_m3: must be in [900, 1100], got 2000"},
      {"depth unknown",
       linuxDoc(
           {{"can", "can:\n  interface: can0\n  node_id: 1\n  depth:\n    density: 1000 #<\n"}}),
       "can.depth.density: unknown key"},
      {"collision key",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  collision:\n"
                  "    key: collision_adc #<\n"}}),
       "can.collision.key: at most 8 characters (a single-frame KeyValue), got 'collision_adc'"},
      {"collision hysteresis",
       linuxDoc({{"can",
                  "can:\n  interface: can0\n  node_id: 1\n  collision: #<\n"
                  "    contact_v: 1.0\n    release_v: 1.2\n"}}),
       "can.collision: release_v must be below contact_v (hysteresis)"},
      // gpio
      {"gpio without leak",
       linuxDoc({{"gpio", "gpio: #<\n  kill_switch: {chip: gpiochip0, line: 17}\n"}}),
       "gpio.leak: missing required field"},
      {"gpio without line",
       linuxDoc(
           {{"gpio", "gpio:\n  kill_switch: {chip: gpiochip0} #<\n  leak: {chip: c, line: 1}\n"}}),
       "gpio.kill_switch.line: missing required field"},
      {"gpio bias",
       linuxDoc({{"gpio",
                  "gpio:\n  kill_switch: {chip: gpiochip0, line: 17, bias: pullup} #<\n"
                  "  leak: {chip: c, line: 1}\n"}}),
       "gpio.kill_switch.bias: expected one of as_is, disabled, pull_up, pull_down, got 'pullup'"},
      {"gpio offset",
       linuxDoc({{"gpio",
                  "gpio:\n  kill_switch: {chip: gpiochip0, line: 17}\n"
                  "  leak: {chip: c, line: -3} #<\n"}}),
       "gpio.leak.line: an offset must be in 0..65535, got -3"},
      {"gpio light debounce",
       linuxDoc({{"gpio", kLinuxSections.at("gpio") +
                              "  lights: {chip: c, line: 4, debounce_ms: 5} #<\n"}}),
       "gpio.lights.debounce_ms: unknown key"},
      // threads
      {"thread priority", linuxDoc({}, "threads:\n  vision: {sched: fifo, priority: 120} #<\n"),
       "threads.vision.priority: must be in 1..99, got 120"},
      {"helper priority",
       linuxDoc({}, "threads:\n  vision_helper: {sched: fifo, priority: 0} #<\n"),
       "threads.vision_helper.priority: must be in 1..99, got 0"},
      {"fifo without priority", linuxDoc({}, "threads:\n  can: {sched: fifo} #<\n"),
       "threads.can.priority: missing required field (sched: fifo)"},
      {"other with priority", linuxDoc({}, "threads:\n  telemetry: {priority: 5} #<\n"),
       "threads.telemetry.priority: must be in 0..0, got 5"},
      {"thread policy", linuxDoc({}, "threads:\n  control: {sched: rr} #<\n"),
       "threads.control.sched: expected one of other, fifo, got 'rr'"},
      {"thread cpu", linuxDoc({}, "threads:\n  tracker: {cpu: -2} #<\n"),
       "threads.tracker.cpu: must be in -1..1023, got -2"},
      {"lock memory", linuxDoc({}, "threads:\n  lock_memory: maybe #<\n"),
       "threads.lock_memory: expected true or false, got 'maybe'"},
      {"unknown thread", linuxDoc({}, "threads:\n  gui: {sched: other} #<\n"),
       "threads.gui: unknown key"},
      // tracker
      {"tracker particles", linuxDoc({}, "tracker:\n  num_particles: 0 #<\n"),
       "tracker.num_particles: must be in [1, 1000000], got 0"},
      {"tracker outline", linuxDoc({}, "tracker:\n  outline_sigma: -0.1 #<\n"),
       "tracker.outline_sigma: must be in [0, 10], got -0.1"},
      {"tracker typo", linuxDoc({}, "tracker:\n  pixel_sigma: 1 #<\n"),
       "tracker.pixel_sigma: unknown key"},
      {"tracker number", linuxDoc({}, "tracker:\n  detection_probability: high #<\n"),
       "tracker.detection_probability: expected a finite number, got 'high'"},
      // controller
      {"controller gain",
       linuxDoc({{"controller", kLinuxSections.at("controller") + "  yaw_pid: {kp: x} #<\n"}}),
       "controller.yaw_pid.kp: expected a finite number, got 'x'"},
      {"controller without allocation",
       linuxDoc({{"controller", "controller: #<\n  period_s: 0.05\n"}}),
       "controller.allocation: missing required field"},
      {"controller validation",
       linuxDoc({{"controller",
                  kLinuxSections.at("controller") + "  search:\n    depths_m: [1.0, -2.0] #<\n"}}),
       "controller.search.depths_m"},
      {"controller unknown",
       linuxDoc({{"controller", kLinuxSections.at("controller") + "  gains: {} #<\n"}}),
       "controller.gains: unknown key"},
      // telemetry
      {"telemetry rate", linuxDoc({}, "telemetry:\n  rate_hz: 0 #<\n"),
       "telemetry.rate_hz: must be in [0.01, 1000], got 0"},
      {"telemetry path", linuxDoc({}, "telemetry:\n  path: [a.csv] #<\n"),
       "telemetry.path: expected a text, got a list"},
      // sim
      {"sim hal without sim", "hal: sim\n", "sim: missing required field"},
      {"sim without world", "hal: sim\nsim: #<\n  vehicle: ../sim/config/starbug.yaml\n",
       "sim.world: missing required field"},
      {"sim vehicle missing",
       "hal: sim\nsim:\n  vehicle: nope.yaml #<\n  world: ../sim/config/tank.yaml\n",
       "sim.vehicle: " + cfg + "/nope.yaml: cannot open"},
      {"sim seed", simDoc("  seed: -1 #<\n"),
       "sim.seed: must be in 0..9223372036854775807, got -1"},
      {"sim realtime", simDoc("  realtime: fast #<\n"),
       "sim.realtime: expected true or false, got 'fast'"},
      {"sim allocation",
       simDoc("controller:\n  allocation: #<\n    thrusters:\n"
              "      - {wrench: [1, 0, 0, 0, 0, 0]}\n"),
       "controller.allocation: 1 thrusters, but the simulated vehicle (sim.vehicle) has 5"},
      {"sim camera size", simDoc("camera:\n  width: 800 #<\n"),
       "camera.width: 800, but the simulated camera (sim.vehicle) renders 640x480"},
      {"sim unknown key", simDoc("  speed: 2 #<\n"), "sim.speed: unknown key"},
  };
}

TEST(ServiceConfig, RefusalsNameTheFileTheLineAndTheField) {
  TempDir dir("refusals");
  // A calibration with a broken field, to see its own error inside ours.
  dir.write("bad-cal.yaml", "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3}\n");
  int checked = 0;
  for (Refusal c : refusals()) {
    if (std::string(c.what) == "calibration file broken") {
      c.doc = linuxDoc(
          {{"camera", replaced("camera", "calibration: ../data/cameras/default-640x480.yaml",
                               "calibration: " + (dir.path() / "bad-cal.yaml").string() + " #<")}});
      c.message = "camera.calibration: " + (dir.path() / "bad-cal.yaml").string() + ":";
    }
    const auto r = parse(c.doc);
    ASSERT_FALSE(r.ok()) << c.what << ": accepted\n" << c.doc;
    const std::string want = "svc.yaml:" + std::to_string(markedLine(c.doc)) + ": " + c.message;
    EXPECT_EQ(r.error().message.substr(0, want.size()), want)
        << c.what << "\n  got:  " << r.error().message << "\n  want: " << want << "...";
    // SSL_PRINT_REFUSALS=1 prints every message, to read them as a user would.
    if (std::getenv("SSL_PRINT_REFUSALS") != nullptr)
      std::printf("%s\n", r.error().message.c_str());
    ++checked;
  }
  EXPECT_GE(checked, 60);
}

// With hal: sim too, the calibration is the configuration's file: a missing one, or one with a
// broken field, refuses the configuration naming our line and then the file's own.
TEST(ServiceConfig, WithTheSimulatorABadCalibrationIsRefusedByFileAndLine) {
  TempDir dir("sim-calibration");
  const Result<std::string> text = yaml::readFile(kDataDir + "/cameras/default-640x480.yaml");
  ASSERT_TRUE(text.ok()) << text.error().message;
  const std::string& good = *text;
  const std::size_t key = good.find("camera_matrix:");
  ASSERT_NE(key, std::string::npos);
  const int key_line = 1 + static_cast<int>(std::count(good.begin(), good.begin() + key, '\n'));
  const auto edited = [&good](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  };
  dir.write("bad-cal.yaml", edited("data: [500.0, 0.0, 319.5", "data: [0.0, 0.0, 319.5"));
  dir.write("small.yaml", edited("image_width: 640", "image_width: 320"));

  const auto missing = parse(simDoc("camera:\n  calibration: nope.yaml\n"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message,
            "svc.yaml:6: camera.calibration: " + kConfigDir + "/nope.yaml: cannot open");
  const std::string bad = (dir.path() / "bad-cal.yaml").string();
  const auto broken = parse(simDoc("camera:\n  calibration: " + bad + "\n"));
  ASSERT_FALSE(broken.ok());
  const std::string want = "svc.yaml:6: camera.calibration: " + bad + ":" +
                           std::to_string(key_line) + ": camera_matrix: fx and fy must be > 0";
  EXPECT_EQ(broken.error().message.substr(0, want.size()), want) << broken.error().message;
  // And one calibrated at another size than the simulated camera's.
  const auto small =
      parse(simDoc("camera:\n  calibration: " + (dir.path() / "small.yaml").string() + "\n"));
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.error().message.find("was calibrated at 320x480, the camera runs at 640x480"),
            std::string::npos)
      << small.error().message;
}

TEST(ServiceConfig, AMissingFileIsNamed) {
  const auto r = loadServiceConfig("/nonexistent/auv-homing.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/auv-homing.yaml: cannot open");
}

}  // namespace
}  // namespace ssl::config
