// YAML loaders of the simulator's vehicle and world files: strict schema, then validation.
#include "sim/io/sim_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/image_io.hpp"
#include "config/target_yaml.hpp"
#include "config/yaml_support.hpp"

namespace ssl::sim::io {
namespace {

using config::detail::describe;
using config::detail::Entries;
using config::detail::Failure;
using config::detail::lineOf;

constexpr double kDegToRad = std::numbers::pi / 180.0;

enum class Check { kAny, kPositive, kNonNegative };

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Reads fields into the config structs. The first failure sticks: later calls do nothing,
// so a section reads as a flat list of fields and the caller checks once at the end.
class Reader {
 public:
  std::optional<Failure> failure;
  // Field path ("thrusters[1].max_forward_n") -> line, for the validators' messages.
  std::map<std::string, int> lines;

  void fail(int line, const std::string& message) {
    if (!failure) failure = Failure{line, message};
  }

  // The map at `path` (line `line` if it has no position), with only `allowed` keys and all
  // `required` ones. Returns false (and fails) when it is not.
  bool map(const YAML::Node& node, const std::string& path, int line,
           const std::vector<std::string>& allowed, const std::vector<std::string>& required,
           Entries* out) {
    if (failure) return false;
    Entries e;
    if (auto f = config::detail::entries(node, path, line, allowed, &e)) {
      failure = f;
      return false;
    }
    for (const auto& [k, key_line] : e.lines) lines[join(path, k)] = key_line;
    if (auto f = config::detail::requireKeys(e, path, required, lineOf(node, line))) {
      failure = f;
      return false;
    }
    *out = std::move(e);
    return true;
  }

  // A sub-map that may be absent (then `out` is left empty and true is returned).
  bool section(const Entries& parent, const std::string& key, const std::string& path,
               const std::vector<std::string>& allowed, const std::vector<std::string>& required,
               Entries* out) {
    if (failure) return false;
    if (parent.nodes.count(key) == 0) return required.empty();
    return map(parent.nodes.at(key), join(path, key), lineAt(join(path, key)), allowed, required,
               out);
  }

  [[nodiscard]] int lineAt(const std::string& field) const {
    const auto it = lines.find(field);
    return it == lines.end() ? 1 : it->second;
  }

  // Number `key` of `e` (at `path`) times `scale`; absent keeps *out.
  void number(const Entries& e, const std::string& key, const std::string& path, double* out,
              Check check = Check::kAny, double scale = 1.0) {
    if (failure || e.nodes.count(key) == 0) return;
    const std::string field = join(path, key);
    double v = 0.0;
    if (!parseNumber(e.nodes.at(key), field, lineAt(field), &v)) return;
    if (check == Check::kPositive && !(v > 0.0)) {
      return fail(lineAt(field), field + ": must be > 0, got " + num(v));
    }
    if (check == Check::kNonNegative && !(v >= 0.0)) {
      return fail(lineAt(field), field + ": must be >= 0, got " + num(v));
    }
    *out = v * scale;
  }

  void integer(const Entries& e, const std::string& key, const std::string& path, int* out) {
    if (failure || e.nodes.count(key) == 0) return;
    const std::string field = join(path, key);
    double v = 0.0;
    if (!parseNumber(e.nodes.at(key), field, lineAt(field), &v)) return;
    if (v != std::floor(v) || std::abs(v) > 1e9) {
      return fail(lineAt(field), field + ": expected an integer, got " + num(v));
    }
    *out = static_cast<int>(v);
  }

  template <int N>
  void vector(const Entries& e, const std::string& key, const std::string& path,
              Eigen::Matrix<double, N, 1>* out, Check check = Check::kAny) {
    if (failure || e.nodes.count(key) == 0) return;
    const std::string field = join(path, key);
    const YAML::Node& node = e.nodes.at(key);
    const int line = lineOf(node, lineAt(field));
    if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
      return fail(line, field + ": expected a list of " + std::to_string(N) + " numbers, got " +
                            (node.IsSequence() ? std::to_string(node.size()) + " elements"
                                               : describe(node)));
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      const std::string item = field + "[" + std::to_string(i) + "]";
      if (!parseNumber(node[static_cast<std::size_t>(i)], item, line, &v[i])) return;
      if (check == Check::kNonNegative && v[i] < 0.0) {
        return fail(line, item + ": must be >= 0, got " + num(v[i]));
      }
      if (check == Check::kPositive && !(v[i] > 0.0)) {
        return fail(line, item + ": must be > 0, got " + num(v[i]));
      }
    }
    *out = v;
  }

  void text(const Entries& e, const std::string& key, const std::string& path, std::string* out) {
    if (failure || e.nodes.count(key) == 0) return;
    const std::string field = join(path, key);
    const YAML::Node& node = e.nodes.at(key);
    if (!node.IsScalar()) {
      return fail(lineOf(node, lineAt(field)),
                  field + ": expected a string, got " + describe(node));
    }
    *out = node.Scalar();
  }

  void boolean(const Entries& e, const std::string& key, const std::string& path, bool* out) {
    if (failure || e.nodes.count(key) == 0) return;
    const std::string field = join(path, key);
    const YAML::Node& node = e.nodes.at(key);
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
      return fail(lineOf(node, lineAt(field)),
                  field + ": expected true or false, got " + describe(node));
    }
    *out = v;
  }

  // The line of the field a validator's message starts with ("thrusters[1].direction: ..."),
  // falling back to its parents, then to line 1.
  [[nodiscard]] int lineForMessage(const std::string& message) const {
    std::string field = message.substr(0, message.find(':'));
    while (!field.empty()) {
      if (auto it = lines.find(field); it != lines.end()) return it->second;
      const std::size_t cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field.resize(cut);
    }
    return 1;
  }

  // Reports a validator's message (if any) at its field's line, prefixed by `prefix`.
  void check(const std::string& prefix, const std::optional<std::string>& message) {
    if (failure || !message) return;
    const std::string m = prefix + *message;
    fail(lineForMessage(m), m);
  }

 private:
  bool parseNumber(const YAML::Node& node, const std::string& field, int line, double* out) {
    double v = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
      fail(lineOf(node, line), field + ": expected a finite number, got " + describe(node));
      return false;
    }
    *out = v;
    return true;
  }
};

// --- vehicle file ---

void readBody(Reader& r, const Entries& top, RigidBodyParams* b) {
  Entries e;
  const std::vector<std::string> keys{
      "mass_kg",           "inertia_kg_m2",       "added_mass",           "linear_damping",
      "quadratic_damping", "displaced_volume_m3", "centre_of_buoyancy_m", "hull_height_m"};
  if (!r.section(top, "body", "", keys, keys, &e)) return;
  r.number(e, "mass_kg", "body", &b->mass_kg, Check::kPositive);
  r.vector(e, "inertia_kg_m2", "body", &b->inertia_kg_m2, Check::kPositive);
  r.vector(e, "added_mass", "body", &b->added_mass, Check::kNonNegative);
  r.vector(e, "linear_damping", "body", &b->linear_damping, Check::kNonNegative);
  r.vector(e, "quadratic_damping", "body", &b->quadratic_damping, Check::kNonNegative);
  r.number(e, "displaced_volume_m3", "body", &b->displaced_volume_m3, Check::kPositive);
  r.vector(e, "centre_of_buoyancy_m", "body", &b->centre_of_buoyancy_m);
  r.number(e, "hull_height_m", "body", &b->hull_height_m, Check::kPositive);
}

void readThrusters(Reader& r, const Entries& top, std::vector<ThrusterParams>* out) {
  if (r.failure) return;
  const YAML::Node& list = top.nodes.at("thrusters");
  const int line = r.lineAt("thrusters");
  if (!list.IsSequence() || list.size() == 0) {
    return r.fail(line, "thrusters: expected a list of thrusters, got " +
                            (list.IsSequence() ? std::string("an empty list") : describe(list)));
  }
  const std::vector<std::string> keys{"name",          "position_m",    "direction",
                                      "max_forward_n", "max_reverse_n", "time_constant_s"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "thrusters[" + std::to_string(i) + "]";
    const YAML::Node node = list[i];
    r.lines[path] = lineOf(node, line);
    Entries e;
    if (!r.map(node, path, line, keys, keys, &e)) return;
    ThrusterParams t;
    r.text(e, "name", path, &t.name);
    r.vector(e, "position_m", path, &t.position_m);
    r.vector(e, "direction", path, &t.direction);
    r.number(e, "max_forward_n", path, &t.max_forward_n, Check::kPositive);
    r.number(e, "max_reverse_n", path, &t.max_reverse_n, Check::kPositive);
    r.number(e, "time_constant_s", path, &t.time_constant_s, Check::kNonNegative);
    out->push_back(t);
  }
}

void readImu(Reader& r, const Entries& top, ImuParams* p) {
  Entries e;
  if (!r.section(top, "imu", "",
                 {"rate_hz", "attitude_noise_deg", "heading_noise_deg", "heading_bias_sigma_deg",
                  "gyro_noise_deg_s", "gyro_bias_sigma_deg_s", "gyro_bias_walk_deg_s_sqrt_s",
                  "accel_noise_m_s2", "accel_bias_sigma_m_s2"},
                 {}, &e)) {
    return;
  }
  const Check nn = Check::kNonNegative;
  r.number(e, "rate_hz", "imu", &p->rate_hz, Check::kPositive);
  r.number(e, "attitude_noise_deg", "imu", &p->attitude_noise_rad, nn, kDegToRad);
  r.number(e, "heading_noise_deg", "imu", &p->heading_noise_rad, nn, kDegToRad);
  r.number(e, "heading_bias_sigma_deg", "imu", &p->heading_bias_sigma_rad, nn, kDegToRad);
  r.number(e, "gyro_noise_deg_s", "imu", &p->gyro_noise_rad_s, nn, kDegToRad);
  r.number(e, "gyro_bias_sigma_deg_s", "imu", &p->gyro_bias_sigma_rad_s, nn, kDegToRad);
  r.number(e, "gyro_bias_walk_deg_s_sqrt_s", "imu", &p->gyro_bias_walk_rad_s_sqrt_s, nn, kDegToRad);
  r.number(e, "accel_noise_m_s2", "imu", &p->accel_noise_m_s2, nn);
  r.number(e, "accel_bias_sigma_m_s2", "imu", &p->accel_bias_sigma_m_s2, nn);
}

void readDepth(Reader& r, const Entries& top, DepthParams* p) {
  Entries e;
  if (!r.section(top, "depth", "", {"rate_hz", "noise_pa", "resolution_pa", "position_m"}, {},
                 &e)) {
    return;
  }
  r.number(e, "rate_hz", "depth", &p->rate_hz, Check::kPositive);
  r.number(e, "noise_pa", "depth", &p->noise_pa, Check::kNonNegative);
  r.number(e, "resolution_pa", "depth", &p->resolution_pa, Check::kNonNegative);
  r.vector(e, "position_m", "depth", &p->position_m);
}

void readCollision(Reader& r, const Entries& top, CollisionParams* p) {
  Entries e;
  if (!r.section(
          top, "collision", "",
          {"rate_hz", "baseline_adc", "noise_adc", "full_scale_adc", "travel_m",
           "bumper_stiffness_n_m", "hull_stiffness_n_m", "contact_damping_n_s_m", "board_margin_m"},
          {}, &e)) {
    return;
  }
  const std::string s = "collision";
  r.number(e, "rate_hz", s, &p->rate_hz, Check::kPositive);
  r.number(e, "baseline_adc", s, &p->baseline_adc, Check::kNonNegative);
  r.number(e, "noise_adc", s, &p->noise_adc, Check::kNonNegative);
  r.number(e, "full_scale_adc", s, &p->full_scale_adc, Check::kPositive);
  r.number(e, "travel_m", s, &p->travel_m, Check::kPositive);
  r.number(e, "bumper_stiffness_n_m", s, &p->bumper_stiffness_n_m, Check::kNonNegative);
  r.number(e, "hull_stiffness_n_m", s, &p->hull_stiffness_n_m, Check::kNonNegative);
  r.number(e, "contact_damping_n_s_m", s, &p->contact_damping_n_s_m, Check::kNonNegative);
  r.number(e, "board_margin_m", s, &p->board_margin_m, Check::kNonNegative);
}

void readCamera(Reader& r, const Entries& top, CameraParams* p) {
  Entries e;
  if (!r.section(top, "camera", "",
                 {"intrinsics", "position_m", "heading_deg", "pitch_deg", "roll_deg", "fps",
                  "supersample", "paper_dn", "ink_dn", "background_dn", "spot_falloff",
                  "blur_sigma_px", "noise_sigma_dn"},
                 {}, &e)) {
    return;
  }
  const std::string s = "camera";
  Entries k;
  const std::vector<std::string> intrinsics{"width", "height", "fx", "fy", "cx", "cy"};
  if (r.section(e, "intrinsics", s, intrinsics, intrinsics, &k) && !k.nodes.empty()) {
    const std::string ks = "camera.intrinsics";
    r.integer(k, "width", ks, &p->intrinsics.width);
    r.integer(k, "height", ks, &p->intrinsics.height);
    r.number(k, "fx", ks, &p->intrinsics.fx, Check::kPositive);
    r.number(k, "fy", ks, &p->intrinsics.fy, Check::kPositive);
    r.number(k, "cx", ks, &p->intrinsics.cx);
    r.number(k, "cy", ks, &p->intrinsics.cy);
  }
  r.vector(e, "position_m", s, &p->position_m);
  r.number(e, "heading_deg", s, &p->heading_rad, Check::kAny, kDegToRad);
  r.number(e, "pitch_deg", s, &p->pitch_rad, Check::kAny, kDegToRad);
  r.number(e, "roll_deg", s, &p->roll_rad, Check::kAny, kDegToRad);
  r.number(e, "fps", s, &p->fps, Check::kPositive);
  r.integer(e, "supersample", s, &p->supersample);
  r.number(e, "paper_dn", s, &p->paper_dn);
  r.number(e, "ink_dn", s, &p->ink_dn);
  r.number(e, "background_dn", s, &p->background_dn);
  r.number(e, "spot_falloff", s, &p->spot_falloff);
  r.number(e, "blur_sigma_px", s, &p->blur_sigma_px, Check::kNonNegative);
  r.number(e, "noise_sigma_dn", s, &p->noise_sigma_dn, Check::kNonNegative);
}

std::optional<Failure> readVehicle(Reader& r, const YAML::Node& root, VehicleConfig* c) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Entries top;
  if (!r.map(root, "", 1,
             {"name", "body", "nose_m", "thrusters", "imu", "depth", "collision", "camera"},
             {"body", "thrusters"}, &top)) {
    return r.failure;
  }
  r.text(top, "name", "", &c->vehicle.name);
  readBody(r, top, &c->vehicle.body);
  r.vector(top, "nose_m", "", &c->vehicle.nose_m);
  readThrusters(r, top, &c->vehicle.thrusters);
  readImu(r, top, &c->imu);
  readDepth(r, top, &c->depth);
  readCollision(r, top, &c->collision);
  readCamera(r, top, &c->camera);
  r.check("", validateVehicle(c->vehicle));
  r.check("imu.", validateImu(c->imu));
  r.check("depth.", validateDepth(c->depth));
  r.check("collision.", validateCollision(c->collision));
  r.check("camera.", validateCamera(c->camera));
  return r.failure;
}

// --- world file ---

std::string resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).string();
}

// position_m, heading_deg, pitch_deg, roll_deg of `e` into `pose`.
void readPose(Reader& r, const Entries& e, const std::string& path, PlanarPose* pose) {
  r.vector(e, "position_m", path, &pose->position_world_m);
  r.number(e, "heading_deg", path, &pose->heading_rad, Check::kAny, kDegToRad);
  r.number(e, "pitch_deg", path, &pose->pitch_rad, Check::kAny, kDegToRad);
  r.number(e, "roll_deg", path, &pose->roll_rad, Check::kAny, kDegToRad);
}

void readTarget(Reader& r, const Entries& top, const std::string& base_dir, WorldConfig* w) {
  Entries e;
  if (!r.section(top, "target", "",
                 {"geometry", "geometry_file", "position_m", "heading_deg", "pitch_deg", "roll_deg",
                  "present_at_start", "sway"},
                 {"position_m"}, &e)) {
    return;
  }
  if (e.nodes.count("geometry") != 0 && e.nodes.count("geometry_file") != 0) {
    return r.fail(r.lineAt("target.geometry_file"),
                  "target.geometry_file: give either geometry or geometry_file, not both");
  }
  std::string geometry = "a3-default";
  r.text(e, "geometry", "target", &geometry);
  if (e.nodes.count("geometry_file") != 0) {
    std::string file;
    r.text(e, "geometry_file", "target", &file);
    if (r.failure) return;
    w->files.push_back(resolve(base_dir, file));
    Result<TargetGeometry> t = config::loadTargetYaml(w->files.back());
    if (!t)
      return r.fail(r.lineAt("target.geometry_file"), "target.geometry_file: " + t.error().message);
    w->target = std::move(t).value();
  } else if (geometry == "a3-default") {
    w->target = TargetGeometry::defaultA3();
  } else if (geometry == "a1-long-range") {
    w->target = TargetGeometry::longRangeA1();
  } else if (!r.failure) {
    return r.fail(
        r.lineAt("target.geometry"),
        "target.geometry: must be 'a3-default' or 'a1-long-range', got '" + geometry + "'");
  }
  readPose(r, e, "target", &w->placement.pose);
  r.boolean(e, "present_at_start", "target", &w->placement.present_at_start);
  Entries s;
  if (r.section(e, "sway", "target", {"translation_m", "rotation_deg", "period_s"}, {}, &s)) {
    r.number(s, "translation_m", "target.sway", &w->placement.sway.translation_m,
             Check::kNonNegative);
    r.number(s, "rotation_deg", "target.sway", &w->placement.sway.rotation_rad, Check::kNonNegative,
             kDegToRad);
    r.number(s, "period_s", "target.sway", &w->placement.sway.period_s, Check::kPositive);
  }
}

void readSchedule(Reader& r, const Entries& top, std::vector<TargetEvent>* out) {
  if (r.failure || top.nodes.count("schedule") == 0) return;
  const YAML::Node& list = top.nodes.at("schedule");
  const int line = r.lineAt("schedule");
  if (!list.IsSequence()) {
    return r.fail(line, "schedule: expected a list of events, got " + describe(list));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "schedule[" + std::to_string(i) + "]";
    const YAML::Node node = list[i];
    r.lines[path] = lineOf(node, line);
    Entries e;
    if (!r.map(node, path, line, {"t_s", "action", "by_m", "to", "duration_s"}, {"t_s", "action"},
               &e)) {
      return;
    }
    TargetEvent ev;
    r.number(e, "t_s", path, &ev.t_s, Check::kNonNegative);
    std::string action;
    r.text(e, "action", path, &action);
    if (r.failure) return;
    const bool has_by = e.nodes.count("by_m") != 0;
    const bool has_to = e.nodes.count("to") != 0;
    const int action_line = r.lineAt(path + ".action");
    if (action == "remove" || action == "replace") {
      ev.kind = action == "remove" ? TargetEventKind::kRemove : TargetEventKind::kReplace;
      if (has_by || has_to || e.nodes.count("duration_s") != 0) {
        return r.fail(action_line, path + ": '" + action + "' takes no by_m, to or duration_s");
      }
    } else if (action == "move") {
      ev.kind = TargetEventKind::kMove;
      if (has_by == has_to) {
        return r.fail(action_line, path + ": 'move' needs exactly one of by_m and to");
      }
      r.vector(e, "by_m", path, &ev.by_m);
      Entries to;
      if (has_to && r.section(e, "to", path, {"position_m", "heading_deg", "pitch_deg", "roll_deg"},
                              {"position_m"}, &to)) {
        PlanarPose pose;
        readPose(r, to, path + ".to", &pose);
        ev.move_to = true;
        ev.to = pose;
      }
      r.number(e, "duration_s", path, &ev.duration_s, Check::kNonNegative);
    } else {
      return r.fail(action_line,
                    path + ".action: must be 'remove', 'replace' or 'move', got '" + action + "'");
    }
    out->push_back(ev);
  }
}

void readDistractors(Reader& r, const Entries& top, std::vector<Distractor>* out) {
  if (r.failure || top.nodes.count("distractors") == 0) return;
  const YAML::Node& list = top.nodes.at("distractors");
  const int line = r.lineAt("distractors");
  if (!list.IsSequence()) {
    return r.fail(line, "distractors: expected a list, got " + describe(list));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "distractors[" + std::to_string(i) + "]";
    const YAML::Node node = list[i];
    Entries e;
    if (!r.map(node, path, line,
               {"kind", "position_m", "heading_deg", "pitch_deg", "roll_deg", "radius_m"},
               {"kind", "position_m"}, &e)) {
      return;
    }
    Distractor d;
    std::string kind;
    r.text(e, "kind", path, &kind);
    if (kind == "single_circle") {
      d.kind = DistractorKind::kSingleCircle;
    } else if (kind == "ring_texture") {
      d.kind = DistractorKind::kRingTexture;
    } else if (!r.failure) {
      return r.fail(r.lineAt(path + ".kind"),
                    path + ".kind: must be 'single_circle' or 'ring_texture', got '" + kind + "'");
    }
    readPose(r, e, path, &d.pose);
    r.number(e, "radius_m", path, &d.radius_m, Check::kPositive);
    out->push_back(d);
  }
}

std::optional<Failure> readWorld(Reader& r, const YAML::Node& root, const std::string& base_dir,
                                 WorldConfig* w) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Entries top;
  if (!r.map(root, "", 1,
             {"step_ms", "environment", "optics", "current", "start", "target", "schedule",
              "distractors", "background_image"},
             {"target"}, &top)) {
    return r.failure;
  }
  double step_ms = static_cast<double>(w->step_ns) * 1e-6;
  r.number(top, "step_ms", "", &step_ms, Check::kPositive);
  w->step_ns = std::llround(step_ms * 1e6);
  if (!r.failure && (w->step_ns < 100'000 || w->step_ns > 20'000'000)) {
    r.fail(r.lineAt("step_ms"), "step_ms: must be in [0.1, 20], got " + num(step_ms));
  }

  Entries env;
  if (r.section(top, "environment", "",
                {"water_density_kg_m3", "gravity_m_s2", "surface_pressure_pa"}, {}, &env)) {
    r.number(env, "water_density_kg_m3", "environment", &w->environment.water_density_kg_m3,
             Check::kPositive);
    r.number(env, "gravity_m_s2", "environment", &w->environment.gravity_m_s2, Check::kPositive);
    r.number(env, "surface_pressure_pa", "environment", &w->environment.surface_pressure_pa,
             Check::kNonNegative);
  }
  Entries optics;
  if (r.section(top, "optics", "", {"attenuation_per_m", "backscatter_dn"}, {}, &optics)) {
    r.number(optics, "attenuation_per_m", "optics", &w->optics.attenuation_per_m,
             Check::kNonNegative);
    r.number(optics, "backscatter_dn", "optics", &w->optics.backscatter_dn, Check::kNonNegative);
  }
  Entries current;
  if (r.section(top, "current", "",
                {"mean_m_s", "gust_sigma_m_s", "vertical_fraction", "gust_period_s"}, {},
                &current)) {
    r.vector(current, "mean_m_s", "current", &w->current.mean_world_m_s);
    r.number(current, "gust_sigma_m_s", "current", &w->current.gust_sigma_m_s, Check::kNonNegative);
    r.number(current, "vertical_fraction", "current", &w->current.vertical_fraction,
             Check::kNonNegative);
    r.number(current, "gust_period_s", "current", &w->current.gust_period_s, Check::kPositive);
  }
  Entries start;
  if (r.section(top, "start", "", {"position_m", "heading_deg"}, {}, &start)) {
    r.vector(start, "position_m", "start", &w->start.position_world_m);
    r.number(start, "heading_deg", "start", &w->start.heading_rad, Check::kAny, kDegToRad);
  }
  readTarget(r, top, base_dir, w);
  readSchedule(r, top, &w->placement.schedule);
  readDistractors(r, top, &w->distractors);
  if (!r.failure && top.nodes.count("background_image") != 0) {
    std::string file;
    r.text(top, "background_image", "", &file);
    if (!r.failure) {
      w->files.push_back(resolve(base_dir, file));
      Result<Image<std::uint8_t>> img = ssl::io::readImage(w->files.back());
      if (!img) {
        r.fail(r.lineAt("background_image"), "background_image: " + img.error().message);
      } else {
        w->background_image = std::move(img).value();
      }
    }
  }

  r.check("environment.", validateEnvironment(w->environment));
  r.check("optics.", validateOptics(w->optics));
  r.check("current.", validateCurrent(w->current));
  r.check("target.", validateTarget(w->target));
  const std::optional<std::string> placement = validatePlacement(w->placement);
  r.check(placement && placement->rfind("schedule", 0) == 0 ? "" : "target.", placement);
  return r.failure;
}

}  // namespace

Result<VehicleConfig> parseVehicleYaml(const std::string& text, const std::string& name) {
  VehicleConfig c;
  Reader r;
  if (auto e = config::detail::parseDocument(
          text, name, [&](const YAML::Node& root) { return readVehicle(r, root, &c); })) {
    return *e;
  }
  return c;
}

Result<VehicleConfig> loadVehicleYaml(const std::string& path) {
  Result<std::string> text = config::detail::readFile(path);
  if (!text) return text.error();
  return parseVehicleYaml(*text, path);
}

Result<WorldConfig> parseWorldYaml(const std::string& text, const std::string& name,
                                   const std::string& base_dir) {
  WorldConfig w;
  Reader r;
  if (auto e = config::detail::parseDocument(
          text, name, [&](const YAML::Node& root) { return readWorld(r, root, base_dir, &w); })) {
    return *e;
  }
  return w;
}

Result<WorldConfig> loadWorldYaml(const std::string& path) {
  Result<std::string> text = config::detail::readFile(path);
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

}  // namespace ssl::sim::io
