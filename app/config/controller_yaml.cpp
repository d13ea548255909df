// Controller YAML loader: strict schema (unknown keys, wrong types), thruster geometry to the
// allocation matrix, then ControllerConfig::validate() placed at the line of its field.
#include "config/controller_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "config/yaml_support.hpp"

namespace ssl::config {
namespace {

using control::ControllerConfig;
using control::PidConfig;
using detail::describe;
using detail::Failure;
using detail::lineOf;

// One optional key of a map and how to read it.
struct Field {
  std::string key;
  std::function<std::optional<Failure>(const YAML::Node& node, const std::string& field, int line)>
      read;
};

class Reader {
 public:
  Reader(std::string root, std::map<std::string, int>* lines)
      : root_(std::move(root)), lines_(lines) {}

  // "search.depths_m" as messages spell it (with the caller's prefix).
  [[nodiscard]] std::string full(const std::string& rel) const {
    if (rel.empty()) return root_;
    return root_.empty() ? rel : root_ + "." + rel;
  }

  // Reads the map at `rel` with the keys of `fields` (all optional).
  std::optional<Failure> map(const YAML::Node& node, const std::string& rel, int line,
                             const std::vector<Field>& fields) {
    std::vector<std::string> allowed;
    for (const Field& f : fields) allowed.push_back(f.key);
    detail::Entries e;
    if (auto f = detail::entries(node, full(rel), line, allowed, &e)) return f;
    for (const Field& f : fields) {
      const auto it = e.nodes.find(f.key);
      if (it == e.nodes.end()) continue;
      const std::string field = rel.empty() ? f.key : rel + "." + f.key;
      const int key_line = e.lines.at(f.key);
      (*lines_)[field] = key_line;
      if (auto fail = f.read(it->second, field, key_line)) return fail;
    }
    return std::nullopt;
  }

  std::optional<Failure> number(const YAML::Node& n, const std::string& field, int line,
                                double* out) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      return Failure{lineOf(n, line),
                     full(field) + ": expected a finite number, got " + describe(n)};
    }
    *out = v;
    return std::nullopt;
  }

  std::optional<Failure> integer(const YAML::Node& n, const std::string& field, int line,
                                 int* out) const {
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
      return Failure{lineOf(n, line), full(field) + ": expected an integer, got " + describe(n)};
    }
    *out = v;
    return std::nullopt;
  }

  std::optional<Failure> boolean(const YAML::Node& n, const std::string& field, int line,
                                 bool* out) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      return Failure{lineOf(n, line), full(field) + ": expected true or false, got " + describe(n)};
    }
    *out = v;
    return std::nullopt;
  }

  template <typename E>
  std::optional<Failure> choice(const YAML::Node& n, const std::string& field, int line,
                                const std::vector<std::pair<std::string, E>>& options,
                                E* out) const {
    std::string names;
    for (const auto& [text, value] : options) {
      names += (names.empty() ? "" : ", ") + text;
      if (n.IsScalar() && n.Scalar() == text) {
        *out = value;
        return std::nullopt;
      }
    }
    return Failure{lineOf(n, line),
                   full(field) + ": expected one of " + names + ", got " + describe(n)};
  }

  // A list of exactly `size` numbers (size 0: any non-empty length), into `out`.
  std::optional<Failure> numbers(const YAML::Node& n, const std::string& field, int line,
                                 std::size_t size, std::vector<double>* out) {
    const int l = lineOf(n, line);
    if (!n.IsSequence() || (size != 0 && n.size() != size) || n.size() == 0) {
      const std::string want =
          size != 0 ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
      return Failure{l,
                     full(field) + ": expected " + want + ", got " +
                         (n.IsSequence() ? std::to_string(n.size()) + " elements" : describe(n))};
    }
    out->assign(n.size(), 0.0);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string item = field + "[" + std::to_string(i) + "]";
      (*lines_)[item] = lineOf(n[i], l);
      if (auto f = number(n[i], item, l, &(*out)[i])) return f;
    }
    return std::nullopt;
  }

  Field num(const std::string& key, double* out) {
    return {key, [this, out](const YAML::Node& n, const std::string& f, int l) {
              return number(n, f, l, out);
            }};
  }
  Field flag(const std::string& key, bool* out) {
    return {key, [this, out](const YAML::Node& n, const std::string& f, int l) {
              return boolean(n, f, l, out);
            }};
  }
  Field action(const std::string& key, control::SafeAction* out) {
    return {key, [this, out](const YAML::Node& n, const std::string& f, int l) {
              return choice<control::SafeAction>(n, f, l,
                                                 {{"stop", control::SafeAction::kStop},
                                                  {"surface", control::SafeAction::kSurface}},
                                                 out);
            }};
  }
  Field section(const std::string& key, std::vector<Field> fields) {
    return {key, [this, fields = std::move(fields)](const YAML::Node& n, const std::string& f,
                                                    int l) { return map(n, f, l, fields); }};
  }

  Field pid(const std::string& key, PidConfig* p) {
    return section(key, {num("kp", &p->kp),
                         num("ki", &p->ki),
                         num("kd", &p->kd),
                         num("output_min", &p->output_min),
                         num("output_max", &p->output_max),
                         num("rate_limit_per_s", &p->rate_limit_per_s),
                         num("derivative_filter_s", &p->derivative_filter_s),
                         {"anti_windup",
                          [this, p](const YAML::Node& n, const std::string& f, int l) {
                            return choice<control::AntiWindup>(
                                n, f, l,
                                {{"none", control::AntiWindup::kNone},
                                 {"clamp", control::AntiWindup::kClamp},
                                 {"back_calculation", control::AntiWindup::kBackCalculation}},
                                &p->anti_windup);
                          }},
                         num("tracking_gain_per_s", &p->tracking_gain_per_s),
                         num("integral_limit", &p->integral_limit),
                         num("integral_zone", &p->integral_zone),
                         flag("wrap_angle", &p->wrap_angle)});
  }

  // allocation: thrusters (required), weights, axis_priority.
  std::optional<Failure> allocation(const YAML::Node& node, const std::string& rel, int line,
                                    control::AllocationConfig* a) {
    detail::Entries e;
    if (auto f =
            detail::entries(node, full(rel), line, {"thrusters", "weights", "axis_priority"}, &e)) {
      return f;
    }
    for (const auto& [k, l] : e.lines) (*lines_)[rel + "." + k] = l;
    if (auto f = detail::requireKeys(e, full(rel), {"thrusters"}, lineOf(node, line))) return f;
    const YAML::Node& list = e.nodes["thrusters"];
    const std::string tf = rel + ".thrusters";
    const int tl = e.lines["thrusters"];
    if (!list.IsSequence() || list.size() == 0 ||
        list.size() > static_cast<std::size_t>(control::kMaxThrusters)) {
      return Failure{
          lineOf(list, tl),
          full(tf) + ": expected a list of 1.." + std::to_string(control::kMaxThrusters) +
              " thrusters, got " +
              (list.IsSequence() ? std::to_string(list.size()) + " elements" : describe(list))};
    }
    a->thruster_count = static_cast<int>(list.size());
    a->matrix.setZero();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = tf + "[" + std::to_string(i) + "]";
      const int il = lineOf(list[i], tl);
      (*lines_)[item] = il;
      detail::Entries t;
      if (auto f = detail::entries(list[i], full(item), il,
                                   {"position_m", "direction", "max_thrust_n", "wrench"}, &t)) {
        return f;
      }
      const auto col = static_cast<Eigen::Index>(i);
      if (t.nodes.count("wrench") != 0) {
        if (t.nodes.size() != 1) {
          return Failure{il, full(item) +
                                 ": give either wrench or position_m, direction and "
                                 "max_thrust_n, not both"};
        }
        std::vector<double> w;
        if (auto f = numbers(t.nodes["wrench"], item + ".wrench", il, 6, &w)) return f;
        for (int r = 0; r < 6; ++r) a->matrix(r, col) = w[static_cast<std::size_t>(r)];
        continue;
      }
      if (auto f =
              detail::requireKeys(t, full(item), {"position_m", "direction", "max_thrust_n"}, il)) {
        return f;
      }
      std::vector<double> pos;
      std::vector<double> dir;
      double thrust = 0.0;
      if (auto f = numbers(t.nodes["position_m"], item + ".position_m", il, 3, &pos)) return f;
      if (auto f = numbers(t.nodes["direction"], item + ".direction", il, 3, &dir)) return f;
      if (auto f = number(t.nodes["max_thrust_n"], item + ".max_thrust_n", il, &thrust)) return f;
      const Eigen::Vector3d d(dir[0], dir[1], dir[2]);
      if (!(d.norm() > 1e-9)) {
        return Failure{t.lines["direction"], full(item) + ".direction: must not be zero"};
      }
      if (!(thrust > 0.0)) {
        return Failure{t.lines["max_thrust_n"], full(item) + ".max_thrust_n: must be > 0, got " +
                                                    describe(t.nodes["max_thrust_n"])};
      }
      // The direction is normalised: it says where the thrust points, max_thrust_n how much.
      const Eigen::Vector3d force = thrust * d.normalized();
      const Eigen::Vector3d r(pos[0], pos[1], pos[2]);
      a->matrix.block<3, 1>(0, col) = force;
      a->matrix.block<3, 1>(3, col) = r.cross(force);
    }
    if (e.nodes.count("weights") != 0) {
      std::vector<double> w;
      if (auto f =
              numbers(e.nodes["weights"], rel + ".weights", e.lines["weights"], list.size(), &w)) {
        return f;
      }
      for (std::size_t i = 0; i < w.size(); ++i) a->weights[i] = w[i];
    }
    if (e.nodes.count("axis_priority") != 0) {
      std::vector<Field> axes;
      for (int ax = 0; ax < control::kAxes; ++ax) {
        axes.push_back({control::axisName(ax),
                        [this, a, ax](const YAML::Node& n, const std::string& f, int l) {
                          return integer(n, f, l, &a->axis_priority[static_cast<std::size_t>(ax)]);
                        }});
      }
      if (auto f = map(e.nodes["axis_priority"], rel + ".axis_priority", e.lines["axis_priority"],
                       axes)) {
        return f;
      }
    }
    return std::nullopt;
  }

  std::optional<Failure> controller(const YAML::Node& node, int line, ControllerConfig* c,
                                    bool require_allocation) {
    if (!node.IsDefined() || node.IsNull()) {
      if (!require_allocation) return std::nullopt;
      return Failure{line, (root_.empty() ? std::string("document") : root_) +
                               ": empty (the allocation is required)"};
    }
    using control::DepthStep;
    using control::DockedAction;
    using control::SearchPattern;
    bool has_allocation = false;
    const std::vector<Field> top =
        {
            num("period_s", &c->period_s),
            num("max_dt_s", &c->max_dt_s),
            section("target", {num("min_confidence", &c->target.min_confidence),
                               num("max_age_s", &c->target.max_age_s),
                               num("lost_grace_s", &c->target.lost_grace_s)}),
            section("search", {num("yaw_rate_rad_s", &c->search.yaw_rate_rad_s),
                               num("max_yaw_lead_rad", &c->search.max_yaw_lead_rad),
                               {"depths_m",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return numbers(n, f, l, 0, &c->search.depths_m);
                                }},
                               {"depth_step",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return choice<DepthStep>(n, f, l,
                                                           {{"full_turn", DepthStep::kFullTurn},
                                                            {"timer", DepthStep::kTimer}},
                                                           &c->search.depth_step);
                                }},
                               num("step_period_s", &c->search.step_period_s),
                               {"pattern",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return choice<SearchPattern>(
                                      n, f, l,
                                      {{"spin", SearchPattern::kSpin},
                                       {"expanding_square", SearchPattern::kExpandingSquare}},
                                      &c->search.pattern);
                                }},
                               {"spins_per_stop",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return integer(n, f, l, &c->search.spins_per_stop);
                                }},
                               num("leg_s", &c->search.leg_s),
                               num("transit_surge_n", &c->search.transit_surge_n),
                               {"max_legs",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return integer(n, f, l, &c->search.max_legs);
                                }},
                               num("give_up_s", &c->search.give_up_s)}),
            section("align", {num("tolerance_rad", &c->align.tolerance_rad),
                              num("dwell_s", &c->align.dwell_s)}),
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
                             num("dock_current_gain_n_per_m", &c->home.dock_current_gain_n_per_m)}),
            section("docked", {{"collision_threshold_adc",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return integer(n, f, l, &c->docked.collision_threshold_adc);
                                }},
                               {"action",
                                [this, c](const YAML::Node& n, const std::string& f, int l) {
                                  return choice<DockedAction>(
                                      n, f, l,
                                      {{"press", DockedAction::kPress},
                                       {"stop", DockedAction::kStop},
                                       {"hold", DockedAction::kHold},
                                       {"back_off", DockedAction::kBackOff}},
                                      &c->docked.action);
                                }},
                               num("press_surge_n", &c->docked.press_surge_n),
                               num("contact_loss_s", &c->docked.contact_loss_s),
                               num("backoff_surge_n", &c->docked.backoff_surge_n),
                               num("backoff_s", &c->docked.backoff_s)}),
            section("lost", {num("timeout_s", &c->lost.timeout_s)}),
            section("safe", {num("surface_heave_n", &c->safe.surface_heave_n)}),
            section("depth", {num("min_depth_m", &c->depth.min_depth_m),
                              num("max_depth_m", &c->depth.max_depth_m),
                              num("ascend_heave_n", &c->depth.ascend_heave_n)}),
            pid("yaw_pid", &c->yaw_pid),
            pid("depth_pid", &c->depth_pid),
            pid("surge_pid", &c->surge_pid),
            pid("sway_pid", &c->sway_pid),
            {"allocation",
             [this, c, &has_allocation](const YAML::Node& n, const std::string& f, int l) {
               has_allocation = true;
               return allocation(n, f, l, &c->allocation);
             }},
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
                                 {"max_missed_deadlines",
                                  [this, c](const YAML::Node& n, const std::string& f, int l) {
                                    return integer(n, f, l, &c->failsafe.max_missed_deadlines);
                                  }}}),
        };
    if (auto f = map(node, "", line, top)) return f;
    if (!has_allocation && require_allocation) {
      return Failure{lineOf(node, line), full("allocation") + ": missing required field"};
    }
    return std::nullopt;
  }

 private:
  std::string root_;
  std::map<std::string, int>* lines_;
};

}  // namespace

namespace detail {

std::optional<ControllerFailure> readController(const YAML::Node& node, const std::string& path,
                                                int line, control::ControllerConfig* out,
                                                std::map<std::string, int>* lines,
                                                bool require_allocation) {
  Reader r(path, lines);
  if (auto f = r.controller(node, line, out, require_allocation)) {
    return ControllerFailure{f->line, f->message};
  }
  return std::nullopt;
}

}  // namespace detail

Result<control::ControllerConfig> parseControllerYaml(const std::string& text,
                                                      const std::string& name) {
  control::ControllerConfig c;
  std::map<std::string, int> lines;
  if (auto err = detail::parseDocument(text, name, [&](const YAML::Node& root) {
        std::optional<Failure> out;
        if (auto f = detail::readController(root, "", 1, &c, &lines)) {
          out = Failure{f->line, f->message};
        }
        return out;
      })) {
    return *err;
  }
  if (Status s = c.validate(); !s) {
    // Allocation messages name the matrix ("allocation.matrix[2][1]"), which the file
    // spells as thrusters: place them at the allocation's line.
    return detail::located(name, detail::lineForMessage(lines, s.error().message, 1),
                           s.error().message);
  }
  return c;
}

Result<control::ControllerConfig> loadControllerYaml(const std::string& path) {
  Result<std::string> text = detail::readFile(path);
  if (!text) return text.error();
  return parseControllerYaml(*text, path);
}

}  // namespace ssl::config
