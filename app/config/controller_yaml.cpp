// Controller YAML loader: strict schema (unknown keys, wrong types), thruster geometry to the
// allocation matrix, then ControllerConfig::validate() placed at the line of its field.
#include "config/controller_yaml.hpp"

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "config/controller_reader.hpp"
#include "yaml/document.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::config {
namespace {

using control::ControllerConfig;
using control::PidConfig;
using yaml::Fail;
using yaml::Failure;
using yaml::Section;

constexpr yaml::Style kStyle{yaml::Style::At::kValue};

// One optional key of a map and how to read it. A map's allowed keys, in its messages' order,
// are its fields' keys; the fields are read in that order too (the first wrong one is told).
struct Field {
  std::string key;
  std::function<Fail(const Section& s)> read;
};

Fail readFields(const Section& s, const std::vector<Field>& fields) {
  for (const Field& f : fields) {
    if (!s.has(f.key)) continue;
    if (auto fail = f.read(s)) return fail;
  }
  return std::nullopt;
}

std::vector<std::string> keysOf(const std::vector<Field>& fields) {
  std::vector<std::string> keys;
  keys.reserve(fields.size());
  for (const Field& f : fields) keys.push_back(f.key);
  return keys;
}

Field num(const std::string& key, double* out) {
  return {key, [key, out](const Section& s) { return s.real(key, out); }};
}
Field whole(const std::string& key, int* out) {
  return {key, [key, out](const Section& s) { return s.integer(key, out); }};
}
Field flag(const std::string& key, bool* out) {
  return {key, [key, out](const Section& s) { return s.boolean(key, out); }};
}
template <typename E>
Field oneOf(const std::string& key, std::vector<std::pair<std::string, E>> options, E* out) {
  return {key, [key, options = std::move(options), out](const Section& s) {
            return s.choice<E>(key, options, out);
          }};
}
Field action(const std::string& key, control::SafeAction* out) {
  return oneOf<control::SafeAction>(
      key, {{"stop", control::SafeAction::kStop}, {"surface", control::SafeAction::kSurface}}, out);
}
Field section(const std::string& key, std::vector<Field> fields) {
  return {key, [key, fields = std::move(fields)](const Section& s) {
            Section sub;
            if (auto f = s.open(key, keysOf(fields), &sub)) return f;
            return readFields(sub, fields);
          }};
}

// A list of `size` numbers (0: any length), each element's line recorded for validate().
Fail numbers(const Section& s, const std::string& key, std::size_t size, std::vector<double>* out) {
  if (auto f = s.numbers(key, size, out)) return f;
  const yaml::Value list = s.value(key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Value item = list.item(i);
    (*s.lines())[item.field()] = item.line();
  }
  return std::nullopt;
}
Field list(const std::string& key, std::vector<double>* out) {
  return {key, [key, out](const Section& s) { return numbers(s, key, 0, out); }};
}

Field pid(const std::string& key, PidConfig* p) {
  using control::AntiWindup;
  return section(
      key,
      {num("kp", &p->kp), num("ki", &p->ki), num("kd", &p->kd), num("output_min", &p->output_min),
       num("output_max", &p->output_max), num("rate_limit_per_s", &p->rate_limit_per_s),
       num("derivative_filter_s", &p->derivative_filter_s),
       oneOf<AntiWindup>("anti_windup",
                         {{"none", AntiWindup::kNone},
                          {"clamp", AntiWindup::kClamp},
                          {"back_calculation", AntiWindup::kBackCalculation}},
                         &p->anti_windup),
       num("tracking_gain_per_s", &p->tracking_gain_per_s),
       num("integral_limit", &p->integral_limit), num("integral_zone", &p->integral_zone),
       flag("wrap_angle", &p->wrap_angle)});
}

// One thruster: its wrench at command +1, or its geometry (position_m, direction,
// max_thrust_n), into column `col` of the matrix.
Fail thruster(const yaml::Value& item, Section::Lines* lines, Eigen::Index col,
              control::AllocationConfig* a) {
  (*lines)[item.field()] = item.line();
  Section t;
  // Its keys' lines are not recorded: validate() names the matrix, not the thrusters.
  if (auto f = Section::open(item.node(), item.field(), item.line(),
                             {"position_m", "direction", "max_thrust_n", "wrench"}, &t, kStyle)) {
    return f;
  }
  const auto record = [&](const std::string& key) {
    const yaml::Value v = t.value(key);
    for (std::size_t i = 0; i < v.size(); ++i) (*lines)[v.item(i).field()] = v.item(i).line();
  };
  if (t.has("wrench")) {
    if (t.size() != 1) {
      return Failure{item.line(), item.field() +
                                      ": give either wrench or position_m, direction and "
                                      "max_thrust_n, not both"};
    }
    std::vector<double> w;
    if (auto f = t.numbers("wrench", 6, &w)) return f;
    record("wrench");
    for (int r = 0; r < 6; ++r) a->matrix(r, col) = w[static_cast<std::size_t>(r)];
    return std::nullopt;
  }
  if (auto f = t.require({"position_m", "direction", "max_thrust_n"})) return f;
  std::vector<double> pos;
  std::vector<double> dir;
  double thrust = 0.0;
  if (auto f = t.numbers("position_m", 3, &pos)) return f;
  record("position_m");
  if (auto f = t.numbers("direction", 3, &dir)) return f;
  record("direction");
  if (auto f = t.real("max_thrust_n", &thrust)) return f;
  const Eigen::Vector3d d(dir[0], dir[1], dir[2]);
  if (!(d.norm() > 1e-9)) return t.bad("direction", "must not be zero");
  if (!(thrust > 0.0)) {
    return t.bad("max_thrust_n", "must be > 0, got " + yaml::describe(t.node("max_thrust_n")));
  }
  // The direction is normalised: it says where the thrust points, max_thrust_n how much.
  const Eigen::Vector3d force = thrust * d.normalized();
  const Eigen::Vector3d r(pos[0], pos[1], pos[2]);
  a->matrix.block<3, 1>(0, col) = force;
  a->matrix.block<3, 1>(3, col) = r.cross(force);
  return std::nullopt;
}

// allocation: thrusters (required), weights, axis_priority.
Fail allocation(const Section& parent, control::AllocationConfig* a) {
  Section s;
  if (auto f = parent.open("allocation", {"thrusters", "weights", "axis_priority"}, &s)) return f;
  if (auto f = s.require({"thrusters"})) return f;
  const yaml::Value list = s.value("thrusters");
  if (!list.isList() || list.size() == 0 ||
      list.size() > static_cast<std::size_t>(control::kMaxThrusters)) {
    return list.bad(
        "expected a list of 1.." + std::to_string(control::kMaxThrusters) + " thrusters, got " +
        (list.isList() ? std::to_string(list.size()) + " elements" : yaml::describe(list.node())));
  }
  a->thruster_count = static_cast<int>(list.size());
  a->matrix.setZero();
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (auto f = thruster(list.item(i), s.lines(), static_cast<Eigen::Index>(i), a)) return f;
  }
  if (s.has("weights")) {
    std::vector<double> w;
    if (auto f = numbers(s, "weights", list.size(), &w)) return f;
    for (std::size_t i = 0; i < w.size(); ++i) a->weights[i] = w[i];
  }
  std::vector<Field> axes;
  for (int ax = 0; ax < control::kAxes; ++ax) {
    axes.push_back(whole(control::axisName(ax), &a->axis_priority[static_cast<std::size_t>(ax)]));
  }
  return readFields(s, {section("axis_priority", std::move(axes))});
}

Fail controller(const YAML::Node& node, const std::string& path, int line, ControllerConfig* c,
                Section::Lines* lines, bool require_allocation) {
  if (!node.IsDefined() || node.IsNull()) {
    if (!require_allocation) return std::nullopt;
    return Failure{line, (path.empty() ? std::string("document") : path) +
                             ": empty (the allocation is required)"};
  }
  using control::DepthStep;
  using control::DockedAction;
  using control::SearchPattern;
  const std::vector<Field> top = {
      num("period_s", &c->period_s),
      num("max_dt_s", &c->max_dt_s),
      section("target", {num("min_confidence", &c->target.min_confidence),
                         num("max_age_s", &c->target.max_age_s),
                         num("lost_grace_s", &c->target.lost_grace_s)}),
      section("search",
              {num("yaw_rate_rad_s", &c->search.yaw_rate_rad_s),
               num("max_yaw_lead_rad", &c->search.max_yaw_lead_rad),
               list("depths_m", &c->search.depths_m),
               oneOf<DepthStep>("depth_step",
                                {{"full_turn", DepthStep::kFullTurn}, {"timer", DepthStep::kTimer}},
                                &c->search.depth_step),
               num("step_period_s", &c->search.step_period_s),
               oneOf<SearchPattern>("pattern",
                                    {{"spin", SearchPattern::kSpin},
                                     {"expanding_square", SearchPattern::kExpandingSquare}},
                                    &c->search.pattern),
               whole("spins_per_stop", &c->search.spins_per_stop), num("leg_s", &c->search.leg_s),
               num("transit_surge_n", &c->search.transit_surge_n),
               whole("max_legs", &c->search.max_legs), num("give_up_s", &c->search.give_up_s),
               flag("hold_position", &c->search.hold_position),
               num("hold_gain_per_s", &c->search.hold_gain_per_s),
               num("hold_speed_m_s", &c->search.hold_speed_m_s)}),
      section("align",
              {num("tolerance_rad", &c->align.tolerance_rad), num("dwell_s", &c->align.dwell_s)}),
      section("home", {num("standoff_m", &c->home.standoff_m),
                       num("max_bearing_for_surge_rad", &c->home.max_bearing_for_surge_rad),
                       flag("track_target_depth", &c->home.track_target_depth),
                       num("depth_offset_m", &c->home.depth_offset_m),
                       num("dock_min_surge_n", &c->home.dock_min_surge_n),
                       num("dock_blind_range_m", &c->home.dock_blind_range_m),
                       num("dock_blind_timeout_s", &c->home.dock_blind_timeout_s),
                       num("dock_final_range_m", &c->home.dock_final_range_m),
                       num("dock_contact_speed_m_s", &c->home.dock_contact_speed_m_s),
                       num("dock_speed_gain_n_per_m", &c->home.dock_speed_gain_n_per_m),
                       num("dock_current_gain_n_per_m", &c->home.dock_current_gain_n_per_m),
                       flag("dock_blind_use_current", &c->home.dock_blind_use_current),
                       num("axis_sigma_rad", &c->home.axis_sigma_rad),
                       num("axis_ki_n_per_m_s", &c->home.axis_ki_n_per_m_s),
                       flag("axis_in_dock", &c->home.axis_in_dock)}),
      section("docked", {whole("collision_threshold_adc", &c->docked.collision_threshold_adc),
                         oneOf<DockedAction>("action",
                                             {{"press", DockedAction::kPress},
                                              {"stop", DockedAction::kStop},
                                              {"hold", DockedAction::kHold},
                                              {"back_off", DockedAction::kBackOff}},
                                             &c->docked.action),
                         num("press_surge_n", &c->docked.press_surge_n),
                         flag("square_to_board", &c->docked.square_to_board),
                         num("contact_loss_s", &c->docked.contact_loss_s),
                         num("backoff_surge_n", &c->docked.backoff_surge_n),
                         num("backoff_s", &c->docked.backoff_s)}),
      section("lost",
              {num("timeout_s", &c->lost.timeout_s), num("return_range_m", &c->lost.return_range_m),
               num("return_speed_m_s", &c->lost.return_speed_m_s),
               num("return_gain_per_s", &c->lost.return_gain_per_s),
               num("max_position_sigma_m", &c->lost.max_position_sigma_m)}),
      section("current", {flag("enabled", &c->current.enabled),
                          num("surge_mass_kg", &c->current.surge_mass_kg),
                          num("sway_mass_kg", &c->current.sway_mass_kg),
                          num("surge_linear_damping", &c->current.surge_linear_damping),
                          num("sway_linear_damping", &c->current.sway_linear_damping),
                          num("surge_quadratic_damping", &c->current.surge_quadratic_damping),
                          num("sway_quadratic_damping", &c->current.sway_quadratic_damping),
                          num("current_walk_m_s_sqrt_s", &c->current.current_walk_m_s_sqrt_s),
                          num("model_walk_m_s_sqrt_s", &c->current.model_walk_m_s_sqrt_s),
                          num("position_sigma_m", &c->current.position_sigma_m),
                          num("position_sigma_per_m", &c->current.position_sigma_per_m),
                          num("initial_sigma_m_s", &c->current.initial_sigma_m_s),
                          num("max_current_m_s", &c->current.max_current_m_s),
                          num("use_below_sigma_m_s", &c->current.use_below_sigma_m_s)}),
      section("safe", {num("surface_heave_n", &c->safe.surface_heave_n)}),
      section("depth",
              {num("min_depth_m", &c->depth.min_depth_m), num("max_depth_m", &c->depth.max_depth_m),
               num("ascend_heave_n", &c->depth.ascend_heave_n)}),
      pid("yaw_pid", &c->yaw_pid),
      pid("depth_pid", &c->depth_pid),
      pid("surge_pid", &c->surge_pid),
      pid("sway_pid", &c->sway_pid),
      {"allocation", [c](const Section& s) { return allocation(s, &c->allocation); }},
      section("failsafe", {num("imu_timeout_s", &c->failsafe.imu_timeout_s),
                           num("depth_timeout_s", &c->failsafe.depth_timeout_s),
                           num("camera_timeout_s", &c->failsafe.camera_timeout_s),
                           num("switch_timeout_s", &c->failsafe.switch_timeout_s),
                           num("esc_timeout_s", &c->failsafe.esc_timeout_s),
                           num("max_depth_m", &c->failsafe.max_depth_m),
                           num("depth_hysteresis_m", &c->failsafe.depth_hysteresis_m),
                           num("mission_time_limit_s", &c->failsafe.mission_time_limit_s),
                           action("mission_time_action", &c->failsafe.mission_time_action),
                           action("sensor_silent_action", &c->failsafe.sensor_silent_action),
                           flag("latch_sensor_silence", &c->failsafe.latch_sensor_silence),
                           action("abort_action", &c->failsafe.abort_action),
                           num("can_recovery_s", &c->failsafe.can_recovery_s),
                           num("depth_stuck_s", &c->failsafe.depth_stuck_s),
                           num("depth_stuck_epsilon_m", &c->failsafe.depth_stuck_epsilon_m),
                           num("depth_stuck_min_demand", &c->failsafe.depth_stuck_min_demand),
                           whole("max_missed_deadlines", &c->failsafe.max_missed_deadlines)}),
  };
  Section s;
  if (auto f = Section::open(node, path, line, keysOf(top), &s, kStyle, lines)) return f;
  if (auto f = readFields(s, top)) return f;
  if (!s.has("allocation") && require_allocation) {
    return Failure{yaml::lineOf(node, line), s.field("allocation") + ": missing required field"};
  }
  return std::nullopt;
}

}  // namespace

namespace detail {

Fail readController(const YAML::Node& node, const std::string& path, int line,
                    control::ControllerConfig* out, std::map<std::string, int>* lines,
                    bool require_allocation) {
  return controller(node, path, line, out, lines, require_allocation);
}

}  // namespace detail

Result<control::ControllerConfig> parseControllerYaml(const std::string& text,
                                                      const std::string& name) {
  control::ControllerConfig c;
  Section::Lines lines;
  if (auto err = yaml::parseDocument(text, name, [&](const YAML::Node& root) {
        return detail::readController(root, "", 1, &c, &lines);
      })) {
    return *err;
  }
  if (Status s = c.validate(); !s) {
    // Allocation messages name the matrix ("allocation.matrix[2][1]"), which the file
    // spells as thrusters: place them at the allocation's line.
    return yaml::located(name, yaml::lineForMessage(lines, s.error().message, 1),
                         s.error().message);
  }
  return c;
}

Result<control::ControllerConfig> loadControllerYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseControllerYaml(*text, path);
}

}  // namespace ssl::config
