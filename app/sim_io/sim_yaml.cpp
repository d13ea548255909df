// YAML loaders of the simulator's vehicle and world files: strict schema, then validation.
#include "sim_io/sim_yaml.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "config/target_yaml.hpp"
#include "io/image_io.hpp"
#include "yaml/document.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::sim_io {

// The simulator's structs this fills (its validators are found by argument).
using sim::CameraParams;
using sim::CollisionParams;
using sim::DepthParams;
using sim::Distractor;
using sim::DistractorKind;
using sim::ImuParams;
using sim::PlanarPose;
using sim::RigidBodyParams;
using sim::SimConfig;
using sim::TargetEvent;
using sim::TargetEventKind;
using sim::ThrusterParams;
using sim::VehicleConfig;
using sim::WorldConfig;

namespace {
using yaml::Fail;
using yaml::Failure;
using yaml::Range;
using yaml::Section;

// Wrong values at their own line; a number out of range shown as read ("must be > 0, got
// 0.001").
constexpr yaml::Style kStyle{yaml::Style::At::kValue, true};

const Range kPositive = Range::positive();
const Range kNonNegative = Range::nonNegative();

// N numbers into an Eigen vector.
template <int N>
Fail vec(const Section& s, const std::string& key, Eigen::Matrix<double, N, 1>* out,
         const Range& range = {}) {
  std::vector<double> v;
  if (auto f = s.numbers(key, N, &v, range)) return f;
  if (!v.empty()) *out = Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
  return std::nullopt;
}

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// plumb_bob coefficients: k1, k2, p1, p2, k3 (or 4, k3 = 0).
Fail distortion(const Section& s, std::array<double, 5>* out) {
  if (!s.has("distortion")) return std::nullopt;
  std::vector<double> v;
  if (auto f = s.numbers("distortion", 0, &v)) return f;
  if (v.size() != 4 && v.size() != 5) {
    return s.bad("distortion",
                 "expected plumb_bob's 5 coefficients [k1, k2, p1, p2, k3] (or 4), got " +
                     std::to_string(v.size()));
  }
  out->fill(0.0);
  std::copy(v.begin(), v.end(), out->begin());
  return std::nullopt;
}

// A validator's message (if any) at its field's line, prefixed by `prefix`.
Fail check(const Section::Lines& lines, const std::string& prefix,
           const std::optional<std::string>& message) {
  if (!message) return std::nullopt;
  const std::string m = prefix + *message;
  return Failure{yaml::lineForMessage(lines, m, 1), m};
}

// --- vehicle file ---

Fail readBody(const Section& top, RigidBodyParams* b) {
  const std::vector<std::string> keys{
      "mass_kg",           "inertia_kg_m2",       "added_mass",           "linear_damping",
      "quadratic_damping", "displaced_volume_m3", "centre_of_buoyancy_m", "hull_height_m"};
  Section s;
  if (auto f = top.open("body", keys, &s)) return f;
  if (auto f = s.require(keys)) return f;
  if (auto f = s.real("mass_kg", &b->mass_kg, kPositive)) return f;
  if (auto f = vec(s, "inertia_kg_m2", &b->inertia_kg_m2, kPositive)) return f;
  if (auto f = vec(s, "added_mass", &b->added_mass, kNonNegative)) return f;
  if (auto f = vec(s, "linear_damping", &b->linear_damping, kNonNegative)) return f;
  if (auto f = vec(s, "quadratic_damping", &b->quadratic_damping, kNonNegative)) return f;
  if (auto f = s.real("displaced_volume_m3", &b->displaced_volume_m3, kPositive)) return f;
  if (auto f = vec(s, "centre_of_buoyancy_m", &b->centre_of_buoyancy_m)) return f;
  return s.real("hull_height_m", &b->hull_height_m, kPositive);
}

Fail readThrusters(const Section& top, std::vector<ThrusterParams>* out) {
  const yaml::Value list = top.value("thrusters");
  if (!list.isList() || list.size() == 0) {
    return top.bad("thrusters", "expected a list of thrusters, got " +
                                    (list.isList() ? std::string("an empty list")
                                                   : yaml::describe(list.node())));
  }
  const std::vector<std::string> keys{"name",          "position_m",    "direction",
                                      "max_forward_n", "max_reverse_n", "time_constant_s"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Value item = list.item(i);
    (*top.lines())[item.field()] = item.line();
    Section s;
    if (auto f = Section::open(item.node(), item.field(), top.keyLine("thrusters"), keys, &s,
                               kStyle, top.lines())) {
      return f;
    }
    if (auto f = s.require(keys)) return f;
    ThrusterParams t;
    if (auto f = s.string("name", &t.name)) return f;
    if (auto f = vec(s, "position_m", &t.position_m)) return f;
    if (auto f = vec(s, "direction", &t.direction)) return f;
    if (auto f = s.real("max_forward_n", &t.max_forward_n, kPositive)) return f;
    if (auto f = s.real("max_reverse_n", &t.max_reverse_n, kPositive)) return f;
    if (auto f = s.real("time_constant_s", &t.time_constant_s, kNonNegative)) return f;
    out->push_back(t);
  }
  return std::nullopt;
}

Fail readImu(const Section& top, ImuParams* p) {
  if (!top.has("imu")) return std::nullopt;
  Section s;
  if (auto f =
          top.open("imu",
                   {"rate_hz", "attitude_noise_deg", "heading_noise_deg", "heading_bias_sigma_deg",
                    "gyro_noise_deg_s", "gyro_bias_sigma_deg_s", "gyro_bias_walk_deg_s_sqrt_s",
                    "gyro_bias_deg_s", "accel_noise_m_s2", "accel_bias_sigma_m_s2"},
                   &s)) {
    return f;
  }
  if (auto f = s.real("rate_hz", &p->rate_hz, kPositive)) return f;
  if (auto f = s.degrees("attitude_noise_deg", &p->attitude_noise_rad, kNonNegative)) return f;
  if (auto f = s.degrees("heading_noise_deg", &p->heading_noise_rad, kNonNegative)) return f;
  if (auto f = s.degrees("heading_bias_sigma_deg", &p->heading_bias_sigma_rad, kNonNegative)) {
    return f;
  }
  if (auto f = s.degrees("gyro_noise_deg_s", &p->gyro_noise_rad_s, kNonNegative)) return f;
  if (auto f = s.degrees("gyro_bias_sigma_deg_s", &p->gyro_bias_sigma_rad_s, kNonNegative)) {
    return f;
  }
  if (auto f =
          s.degrees("gyro_bias_walk_deg_s_sqrt_s", &p->gyro_bias_walk_rad_s_sqrt_s, kNonNegative)) {
    return f;
  }
  if (auto f = vec(s, "gyro_bias_deg_s", &p->gyro_bias_rad_s)) return f;
  p->gyro_bias_rad_s *= kRadPerDeg;
  if (auto f = s.real("accel_noise_m_s2", &p->accel_noise_m_s2, kNonNegative)) return f;
  return s.real("accel_bias_sigma_m_s2", &p->accel_bias_sigma_m_s2, kNonNegative);
}

Fail readDepth(const Section& top, DepthParams* p) {
  if (!top.has("depth")) return std::nullopt;
  Section s;
  if (auto f = top.open("depth", {"rate_hz", "noise_pa", "resolution_pa", "position_m"}, &s)) {
    return f;
  }
  if (auto f = s.real("rate_hz", &p->rate_hz, kPositive)) return f;
  if (auto f = s.real("noise_pa", &p->noise_pa, kNonNegative)) return f;
  if (auto f = s.real("resolution_pa", &p->resolution_pa, kNonNegative)) return f;
  return vec(s, "position_m", &p->position_m);
}

Fail readCollision(const Section& top, CollisionParams* p) {
  if (!top.has("collision")) return std::nullopt;
  Section s;
  if (auto f = top.open(
          "collision",
          {"rate_hz", "baseline_adc", "noise_adc", "full_scale_adc", "travel_m",
           "bumper_stiffness_n_m", "hull_stiffness_n_m", "contact_damping_n_s_m", "board_margin_m"},
          &s)) {
    return f;
  }
  if (auto f = s.real("rate_hz", &p->rate_hz, kPositive)) return f;
  if (auto f = s.real("baseline_adc", &p->baseline_adc, kNonNegative)) return f;
  if (auto f = s.real("noise_adc", &p->noise_adc, kNonNegative)) return f;
  if (auto f = s.real("full_scale_adc", &p->full_scale_adc, kPositive)) return f;
  if (auto f = s.real("travel_m", &p->travel_m, kPositive)) return f;
  if (auto f = s.real("bumper_stiffness_n_m", &p->bumper_stiffness_n_m, kNonNegative)) return f;
  if (auto f = s.real("hull_stiffness_n_m", &p->hull_stiffness_n_m, kNonNegative)) return f;
  if (auto f = s.real("contact_damping_n_s_m", &p->contact_damping_n_s_m, kNonNegative)) {
    return f;
  }
  return s.real("board_margin_m", &p->board_margin_m, kNonNegative);
}

Fail readCamera(const Section& top, CameraParams* p) {
  if (!top.has("camera")) return std::nullopt;
  Section s;
  if (auto f = top.open("camera",
                        {"intrinsics", "position_m", "heading_deg", "pitch_deg", "roll_deg", "fps",
                         "supersample", "paper_dn", "ink_dn", "background_dn", "spot_falloff",
                         "blur_sigma_px", "noise_sigma_dn", "distortion"},
                        &s)) {
    return f;
  }
  if (s.has("intrinsics")) {
    const std::vector<std::string> keys{"width", "height", "fx", "fy", "cx", "cy"};
    Section k;
    if (auto f = s.open("intrinsics", keys, &k)) return f;
    if (auto f = k.require(keys)) return f;
    if (auto f = k.wholeNumber("width", &p->intrinsics.width)) return f;
    if (auto f = k.wholeNumber("height", &p->intrinsics.height)) return f;
    if (auto f = k.real("fx", &p->intrinsics.fx, kPositive)) return f;
    if (auto f = k.real("fy", &p->intrinsics.fy, kPositive)) return f;
    if (auto f = k.real("cx", &p->intrinsics.cx)) return f;
    if (auto f = k.real("cy", &p->intrinsics.cy)) return f;
  }
  if (auto f = vec(s, "position_m", &p->position_m)) return f;
  if (auto f = s.degrees("heading_deg", &p->heading_rad)) return f;
  if (auto f = s.degrees("pitch_deg", &p->pitch_rad)) return f;
  if (auto f = s.degrees("roll_deg", &p->roll_rad)) return f;
  if (auto f = s.real("fps", &p->fps, kPositive)) return f;
  if (auto f = s.wholeNumber("supersample", &p->supersample)) return f;
  if (auto f = s.real("paper_dn", &p->paper_dn)) return f;
  if (auto f = s.real("ink_dn", &p->ink_dn)) return f;
  if (auto f = s.real("background_dn", &p->background_dn)) return f;
  if (auto f = s.real("spot_falloff", &p->spot_falloff)) return f;
  if (auto f = s.real("blur_sigma_px", &p->blur_sigma_px, kNonNegative)) return f;
  if (auto f = distortion(s, &p->distortion)) return f;
  return s.real("noise_sigma_dn", &p->noise_sigma_dn, kNonNegative);
}

Fail readVehicle(const YAML::Node& root, VehicleConfig* c) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Section::Lines lines;
  Section top;
  if (auto f = Section::open(
          root, "", 1,
          {"name", "body", "nose_m", "thrusters", "imu", "depth", "collision", "camera"}, &top,
          kStyle, &lines)) {
    return f;
  }
  if (auto f = top.require({"body", "thrusters"})) return f;
  if (auto f = top.string("name", &c->vehicle.name)) return f;
  if (auto f = readBody(top, &c->vehicle.body)) return f;
  if (auto f = vec(top, "nose_m", &c->vehicle.nose_m)) return f;
  if (auto f = readThrusters(top, &c->vehicle.thrusters)) return f;
  if (auto f = readImu(top, &c->imu)) return f;
  if (auto f = readDepth(top, &c->depth)) return f;
  if (auto f = readCollision(top, &c->collision)) return f;
  if (auto f = readCamera(top, &c->camera)) return f;
  if (auto f = check(lines, "", validateVehicle(c->vehicle))) return f;
  if (auto f = check(lines, "imu.", validateImu(c->imu))) return f;
  if (auto f = check(lines, "depth.", validateDepth(c->depth))) return f;
  if (auto f = check(lines, "collision.", validateCollision(c->collision))) return f;
  return check(lines, "camera.", validateCamera(c->camera));
}

// --- world file ---

std::string resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).string();
}

// position_m, heading_deg, pitch_deg, roll_deg of `s` into `pose`.
Fail readPose(const Section& s, PlanarPose* pose) {
  if (auto f = vec(s, "position_m", &pose->position_world_m)) return f;
  if (auto f = s.degrees("heading_deg", &pose->heading_rad)) return f;
  if (auto f = s.degrees("pitch_deg", &pose->pitch_rad)) return f;
  return s.degrees("roll_deg", &pose->roll_rad);
}

Fail readTarget(const Section& top, const std::string& base_dir, WorldConfig* w) {
  Section s;
  if (auto f = top.open("target",
                        {"geometry", "geometry_file", "position_m", "heading_deg", "pitch_deg",
                         "roll_deg", "present_at_start", "sway"},
                        &s)) {
    return f;
  }
  if (auto f = s.require({"position_m"})) return f;
  if (s.has("geometry") && s.has("geometry_file")) {
    return s.bad("geometry_file", "give either geometry or geometry_file, not both");
  }
  std::string geometry = "a3-default";
  if (auto f = s.string("geometry", &geometry)) return f;
  if (s.has("geometry_file")) {
    std::string file;
    if (auto f = s.string("geometry_file", &file)) return f;
    w->files.push_back(resolve(base_dir, file));
    Result<TargetGeometry> t = config::loadTargetYaml(w->files.back());
    if (!t) return s.bad("geometry_file", t.error().message);
    w->target = std::move(t).value();
  } else if (geometry == "a3-default") {
    w->target = TargetGeometry::defaultA3();
  } else if (geometry == "a1-long-range") {
    w->target = TargetGeometry::longRangeA1();
  } else {
    return s.bad("geometry", "must be 'a3-default' or 'a1-long-range', got '" + geometry + "'");
  }
  if (auto f = readPose(s, &w->placement.pose)) return f;
  if (auto f = s.boolean("present_at_start", &w->placement.present_at_start)) return f;
  if (!s.has("sway")) return std::nullopt;
  Section sway;
  if (auto f = s.open("sway", {"translation_m", "rotation_deg", "period_s"}, &sway)) return f;
  if (auto f = sway.real("translation_m", &w->placement.sway.translation_m, kNonNegative)) {
    return f;
  }
  if (auto f = sway.degrees("rotation_deg", &w->placement.sway.rotation_rad, kNonNegative)) {
    return f;
  }
  return sway.real("period_s", &w->placement.sway.period_s, kPositive);
}

Fail readSchedule(const Section& top, std::vector<TargetEvent>* out) {
  if (!top.has("schedule")) return std::nullopt;
  const yaml::Value list = top.value("schedule");
  if (!list.isList()) {
    return top.bad("schedule", "expected a list of events, got " + yaml::describe(list.node()));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Value item = list.item(i);
    const std::string& path = item.field();
    (*top.lines())[path] = item.line();
    Section s;
    if (auto f =
            Section::open(item.node(), path, top.keyLine("schedule"),
                          {"t_s", "action", "by_m", "to", "duration_s"}, &s, kStyle, top.lines())) {
      return f;
    }
    if (auto f = s.require({"t_s", "action"})) return f;
    TargetEvent ev;
    if (auto f = s.real("t_s", &ev.t_s, kNonNegative)) return f;
    std::string action;
    if (auto f = s.string("action", &action)) return f;
    const bool has_by = s.has("by_m");
    const bool has_to = s.has("to");
    const int action_line = s.keyLine("action");
    if (action == "remove" || action == "replace") {
      ev.kind = action == "remove" ? TargetEventKind::kRemove : TargetEventKind::kReplace;
      if (has_by || has_to || s.has("duration_s")) {
        return Failure{action_line, path + ": '" + action + "' takes no by_m, to or duration_s"};
      }
    } else if (action == "move") {
      ev.kind = TargetEventKind::kMove;
      if (has_by == has_to) {
        return Failure{action_line, path + ": 'move' needs exactly one of by_m and to"};
      }
      if (auto f = vec(s, "by_m", &ev.by_m)) return f;
      if (has_to) {
        Section to;
        if (auto f = s.open("to", {"position_m", "heading_deg", "pitch_deg", "roll_deg"}, &to)) {
          return f;
        }
        if (auto f = to.require({"position_m"})) return f;
        PlanarPose pose;
        if (auto f = readPose(to, &pose)) return f;
        ev.move_to = true;
        ev.to = pose;
      }
      if (auto f = s.real("duration_s", &ev.duration_s, kNonNegative)) return f;
    } else {
      return s.bad("action", "must be 'remove', 'replace' or 'move', got '" + action + "'");
    }
    out->push_back(ev);
  }
  return std::nullopt;
}

Fail readDistractors(const Section& top, std::vector<Distractor>* out) {
  if (!top.has("distractors")) return std::nullopt;
  const yaml::Value list = top.value("distractors");
  if (!list.isList()) {
    return top.bad("distractors", "expected a list, got " + yaml::describe(list.node()));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Value item = list.item(i);
    const std::string& path = item.field();
    Section s;
    if (auto f = Section::open(
            item.node(), path, top.keyLine("distractors"),
            {"kind", "position_m", "heading_deg", "pitch_deg", "roll_deg", "radius_m"}, &s, kStyle,
            top.lines())) {
      return f;
    }
    if (auto f = s.require({"kind", "position_m"})) return f;
    Distractor d;
    std::string kind;
    if (auto f = s.string("kind", &kind)) return f;
    if (kind == "single_circle") {
      d.kind = DistractorKind::kSingleCircle;
    } else if (kind == "ring_texture") {
      d.kind = DistractorKind::kRingTexture;
    } else {
      return s.bad("kind", "must be 'single_circle' or 'ring_texture', got '" + kind + "'");
    }
    if (auto f = readPose(s, &d.pose)) return f;
    if (auto f = s.real("radius_m", &d.radius_m, kPositive)) return f;
    out->push_back(d);
  }
  return std::nullopt;
}

// vehicle_errors: {focal_scale, principal_point_px, distortion, mount_deg, thrust_gain,
// gyro_bias_deg_s}. The thrusters' count is checked against the vehicle by validateSimConfig.
Fail readVehicleErrors(const Section& top, sim::VehicleErrors* e) {
  if (!top.has("vehicle_errors")) return std::nullopt;
  Section s;
  if (auto f = top.open("vehicle_errors",
                        {"focal_scale", "principal_point_px", "distortion", "mount_deg",
                         "thrust_gain", "gyro_bias_deg_s"},
                        &s)) {
    return f;
  }
  if (auto f = s.real("focal_scale", &e->focal_scale, Range::within(0.5, 2.0))) return f;
  if (auto f = vec(s, "principal_point_px", &e->principal_point_px)) return f;
  if (s.has("distortion")) {
    std::array<double, 5> k{};
    if (auto f = distortion(s, &k)) return f;
    e->distortion = k;
  }
  if (auto f = vec(s, "mount_deg", &e->mount_rad)) return f;
  e->mount_rad *= kRadPerDeg;
  if (auto f = s.numbers("thrust_gain", 0, &e->thrust_gain, Range::within(0.01, 2.0))) return f;
  if (auto f = vec(s, "gyro_bias_deg_s", &e->gyro_bias_rad_s)) return f;
  e->gyro_bias_rad_s *= kRadPerDeg;
  return std::nullopt;
}

Fail readWorld(const YAML::Node& root, const std::string& base_dir, WorldConfig* w) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Section::Lines lines;
  Section top;
  if (auto f = Section::open(root, "", 1,
                             {"step_ms", "environment", "optics", "current", "start", "target",
                              "schedule", "distractors", "background_image", "vehicle_errors"},
                             &top, kStyle, &lines)) {
    return f;
  }
  if (auto f = top.require({"target"})) return f;
  if (top.has("step_ms")) {
    double step_ms = 0.0;
    if (auto f = top.real("step_ms", &step_ms, kPositive)) return f;
    w->step_ns = std::llround(step_ms * 1e6);
    if (w->step_ns < 100'000 || w->step_ns > 20'000'000) {
      return top.bad("step_ms", "must be in [0.1, 20], got " + yaml::numberText(step_ms));
    }
  }
  if (top.has("environment")) {
    Section s;
    if (auto f = top.open("environment",
                          {"water_density_kg_m3", "gravity_m_s2", "surface_pressure_pa"}, &s)) {
      return f;
    }
    if (auto f = s.real("water_density_kg_m3", &w->environment.water_density_kg_m3, kPositive)) {
      return f;
    }
    if (auto f = s.real("gravity_m_s2", &w->environment.gravity_m_s2, kPositive)) return f;
    if (auto f = s.real("surface_pressure_pa", &w->environment.surface_pressure_pa, kNonNegative)) {
      return f;
    }
  }
  if (top.has("optics")) {
    Section s;
    if (auto f = top.open("optics", {"attenuation_per_m", "backscatter_dn"}, &s)) return f;
    if (auto f = s.real("attenuation_per_m", &w->optics.attenuation_per_m, kNonNegative)) {
      return f;
    }
    if (auto f = s.real("backscatter_dn", &w->optics.backscatter_dn, kNonNegative)) return f;
  }
  if (top.has("current")) {
    Section s;
    if (auto f = top.open(
            "current", {"mean_m_s", "gust_sigma_m_s", "vertical_fraction", "gust_period_s"}, &s)) {
      return f;
    }
    if (auto f = vec(s, "mean_m_s", &w->current.mean_world_m_s)) return f;
    if (auto f = s.real("gust_sigma_m_s", &w->current.gust_sigma_m_s, kNonNegative)) return f;
    if (auto f = s.real("vertical_fraction", &w->current.vertical_fraction, kNonNegative)) {
      return f;
    }
    if (auto f = s.real("gust_period_s", &w->current.gust_period_s, kPositive)) return f;
  }
  if (top.has("start")) {
    Section s;
    if (auto f = top.open("start", {"position_m", "heading_deg"}, &s)) return f;
    if (auto f = vec(s, "position_m", &w->start.position_world_m)) return f;
    if (auto f = s.degrees("heading_deg", &w->start.heading_rad)) return f;
  }
  if (auto f = readTarget(top, base_dir, w)) return f;
  if (auto f = readSchedule(top, &w->placement.schedule)) return f;
  if (auto f = readDistractors(top, &w->distractors)) return f;
  if (top.has("background_image")) {
    std::string file;
    if (auto f = top.string("background_image", &file)) return f;
    w->files.push_back(resolve(base_dir, file));
    Result<Image<std::uint8_t>> img = ssl::io::readImage(w->files.back());
    if (!img) return top.bad("background_image", img.error().message);
    w->background_image = std::move(img).value();
  }

  if (auto f = readVehicleErrors(top, &w->vehicle_errors)) return f;

  if (auto f = check(lines, "environment.", validateEnvironment(w->environment))) return f;
  if (auto f = check(lines, "optics.", validateOptics(w->optics))) return f;
  if (auto f = check(lines, "current.", validateCurrent(w->current))) return f;
  if (auto f = check(lines, "target.", validateTarget(w->target))) return f;
  const std::optional<std::string> placement = validatePlacement(w->placement);
  return check(lines, placement && placement->rfind("schedule", 0) == 0 ? "" : "target.",
               placement);
}

}  // namespace

Result<VehicleConfig> parseVehicleYaml(const std::string& text, const std::string& name) {
  VehicleConfig c;
  if (auto e = yaml::parseDocument(text, name,
                                   [&](const YAML::Node& root) { return readVehicle(root, &c); })) {
    return *e;
  }
  return c;
}

Result<VehicleConfig> loadVehicleYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseVehicleYaml(*text, path);
}

Result<WorldConfig> parseWorldYaml(const std::string& text, const std::string& name,
                                   const std::string& base_dir) {
  WorldConfig w;
  if (auto e = yaml::parseDocument(
          text, name, [&](const YAML::Node& root) { return readWorld(root, base_dir, &w); })) {
    return *e;
  }
  return w;
}

Result<WorldConfig> loadWorldYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseWorldYaml(*text, path, std::filesystem::path(path).parent_path().string());
}

Result<SimConfig> loadSimConfig(const std::string& vehicle_path, const std::string& world_path) {
  Result<VehicleConfig> vehicle = loadVehicleYaml(vehicle_path);
  if (!vehicle) return vehicle.error();
  Result<WorldConfig> world = loadWorldYaml(world_path);
  if (!world) return world.error();
  SimConfig c{std::move(vehicle).value(), std::move(world).value()};
  if (auto e = validateSimConfig(c)) return Error{world_path + ": " + *e};
  return c;
}

}  // namespace ssl::sim_io
