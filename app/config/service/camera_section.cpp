// auv-homing.yaml's `camera:`: the V4L2 device, the calibration (and the camera model built from
// it), the extrinsics; with hal: sim, the simulated camera's where the file says nothing.
#include <string>
#include <utility>
#include <vector>

#include "config/camera_info_yaml.hpp"
#include "config/camera_model_from_info.hpp"
#include "config/extrinsics_reader.hpp"
#include "config/extrinsics_yaml.hpp"
#include "config/service/section_readers.hpp"
#include "drivers/pixel_format.hpp"
#include "yaml/node_text.hpp"

namespace ssl::config::service_sections {
namespace {

using yaml::Fail;
using yaml::Failure;
using yaml::Section;

// pixel_format: one format or a list of them, best first.
Fail pixelFormats(const Section& s, std::vector<std::uint32_t>* out) {
  const yaml::Value v = s.value("pixel_format");
  std::vector<yaml::Value> items;
  if (v.node().IsScalar()) {
    items.emplace_back(v.node(), v.field(), yaml::lineOf(v.node(), v.line()));
  } else if (v.isList() && v.size() > 0) {
    for (std::size_t i = 0; i < v.size(); ++i) items.push_back(v.item(i));
  } else {
    return v.expected("a format (GREY, YUYV, MJPEG...) or a list of them");
  }
  out->clear();
  for (const yaml::Value& item : items) {
    std::string name = item.node().IsScalar() ? item.node().Scalar() : std::string();
    if (name == "MJPEG") name = "MJPG";  // V4L2's fourcc for Motion-JPEG
    const auto fourcc = drivers::parseFourcc(name);
    if (!fourcc || drivers::lumaSource(*fourcc) == drivers::LumaSource::kUnsupported) {
      return Failure{item.line(), "camera.pixel_format: " + yaml::describe(item.node()) +
                                      " is not a format the driver reads (GREY, NV12, NV21, "
                                      "NV16, NV61, YU12, YV12, 422P, YUYV, YVYU, UYVY, VYUY, "
                                      "MJPEG)"};
    }
    out->push_back(*fourcc);
  }
  return std::nullopt;
}

// The calibration file, which must be at the size the camera runs at, and its model.
Fail calibration(const Section& s, const Context& ctx, CameraSection* cam) {
  if (auto f = readPath(s, "calibration", ctx.base_dir, &cam->calibration_path)) return f;
  Result<CameraInfo> info = loadCameraInfoYaml(cam->calibration_path);
  if (!info) return s.bad("calibration", info.error().message);
  const int w = cam->device.width;
  const int h = cam->device.height;
  if (info->image_width != w || info->image_height != h) {
    return s.bad("calibration",
                 cam->calibration_path + " was calibrated at " + std::to_string(info->image_width) +
                     "x" + std::to_string(info->image_height) + ", the camera runs at " +
                     std::to_string(w) + "x" + std::to_string(h) +
                     " (a calibration is not rescaled: calibrate at the size you capture)");
  }
  Result<geometry::CameraModel> model = cameraModelFromInfo(*info, cam->calibration_path);
  if (!model) return s.bad("calibration", model.error().message);
  cam->model = std::move(model).value();
  return std::nullopt;
}

}  // namespace

Fail readCamera(const Section& root, const Context& ctx, CameraSection* out) {
  Section s = Section::absent("camera", 1, kStyle);
  if (root.has("camera")) {
    if (auto f =
            root.open("camera",
                      {"device", "bus_info", "width", "height", "frame_rate_hz", "pixel_format",
                       "buffer_count", "exposure_100us", "gain", "calibration", "extrinsics"},
                      &s)) {
      return f;
    }
  }
  drivers::V4l2CameraConfig& dev = out->device;
  if (!ctx.simHal()) {
    if (!s.has("device") && !s.has("bus_info")) {
      return Failure{s.line(), "camera.device: missing required field (or camera.bus_info)"};
    }
    if (auto f = s.require({"width", "height", "calibration", "extrinsics"})) return f;
  }
  if (auto f = s.text("device", &dev.device_path)) return f;
  if (auto f = s.text("bus_info", &dev.bus_info)) return f;
  if (auto f = s.integer("width", 1, 16384, &dev.width)) return f;
  if (auto f = s.integer("height", 1, 16384, &dev.height)) return f;
  if (auto f = s.real("frame_rate_hz", &dev.frame_rate_hz, yaml::Range::within(0.1, 1000.0))) {
    return f;
  }
  if (auto f = s.integer("buffer_count", 2, 32, &dev.buffer_count)) return f;
  if (s.has("exposure_100us")) {
    std::int32_t e = 0;
    if (auto f = s.integer("exposure_100us", 1, 10'000'000, &e)) return f;
    dev.exposure_100us = e;
  }
  if (s.has("gain")) {
    std::int32_t g = 0;
    if (auto f = s.integer("gain", -1'000'000, 1'000'000, &g)) return f;
    dev.gain = g;
  }
  if (s.has("pixel_format")) {
    if (auto f = pixelFormats(s, &dev.pixel_formats)) return f;
  }
  if (ctx.simHal()) {
    // The simulated camera renders at its own size: the configuration must agree.
    const auto& in = ctx.sim->vehicle.camera.intrinsics;
    for (const auto& [key, want] : {std::pair{"width", in.width}, std::pair{"height", in.height}}) {
      const int got = std::string(key) == "width" ? dev.width : dev.height;
      if (s.has(key) && got != want) {
        return s.bad(key, std::to_string(got) +
                              ", but the simulated camera (sim.vehicle) renders " +
                              std::to_string(in.width) + "x" + std::to_string(in.height));
      }
    }
    dev.width = in.width;
    dev.height = in.height;
    dev.frame_rate_hz = ctx.sim->vehicle.camera.fps;
  }
  if (s.has("calibration")) {
    if (auto f = calibration(s, ctx, out)) return f;
  } else {  // hal: sim (linux requires the key): the simulated camera's ideal pinhole
    const auto& in = ctx.sim->vehicle.camera.intrinsics;
    auto model = geometry::CameraModel::create({in.width, in.height, in.fx, in.fy, in.cx, in.cy},
                                               geometry::DistortionModel::kNone, {});
    if (!model) return Failure{s.line(), "camera: the simulated camera: " + model.error().message};
    out->model = std::move(model).value();
  }
  if (s.has("extrinsics")) {
    return detail::readExtrinsics(s.node("extrinsics"), s.field("extrinsics"),
                                  s.keyLine("extrinsics"), &out->T_vehicle_cam);
  }
  // hal: sim: the simulated camera's mount (sim/sim_camera.hpp's convention)
  const auto& p = ctx.sim->vehicle.camera;
  out->T_vehicle_cam.setIdentity();
  out->T_vehicle_cam.linear() = (Eigen::AngleAxisd(p.heading_rad, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix() *
                                nominalForwardCamera();
  out->T_vehicle_cam.translation() = p.position_m;
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
