// Closed-loop scenarios: the scenario list, the lock-step run with the truth, the summaries.
#include "scenario_runner.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>
#include <utility>

#include "auv_homing/telemetry.hpp"
#include "base/vehicle_limits.hpp"
#include "config/service_config.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"
#include "telemetry_row.hpp"
#include "yaml/document.hpp"
#include "yaml/entries.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"

namespace ssl::scenarios {
namespace {

using yaml::describe;
using yaml::Entries;
using yaml::Failure;
using yaml::lineOf;

std::optional<Failure> readNumber(const Entries& e, const std::string& key, const std::string& path,
                                  double lo, double* out) {
  if (e.nodes.count(key) == 0) return std::nullopt;
  const YAML::Node& n = e.nodes.at(key);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v) || v < lo) {
    return Failure{e.lines.at(key), path + "." + key + ": expected a finite number >= " +
                                        std::to_string(lo) + ", got " + describe(n)};
  }
  *out = v;
  return std::nullopt;
}

std::optional<Failure> readText(const Entries& e, const std::string& key, const std::string& path,
                                std::string* out) {
  if (e.nodes.count(key) == 0) return std::nullopt;
  const YAML::Node& n = e.nodes.at(key);
  if (!n.IsScalar() || n.Scalar().empty()) {
    return Failure{e.lines.at(key),
                   path + "." + key + ": expected a file name, got " + describe(n)};
  }
  *out = n.Scalar();
  return std::nullopt;
}

std::string resolve(const std::filesystem::path& base, const std::string& file) {
  const std::filesystem::path p(file);
  return (p.is_absolute() ? p : base / p).lexically_normal().string();
}

double wrapPi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

double heading(const Eigen::Quaterniond& q_world_body) {
  const Eigen::Vector3d x = q_world_body * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

}  // namespace

Result<std::vector<ScenarioSpec>> loadScenarioList(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  const std::string default_vehicle = resolve(base, "../config/starbug.yaml");
  std::vector<ScenarioSpec> list;
  const std::optional<Error> err =
      yaml::parseDocument(*text, path, [&](const YAML::Node& root) -> std::optional<Failure> {
        Entries top;
        if (auto f = yaml::entries(root, "", 1, {"scenarios"}, &top)) return f;
        if (auto f = yaml::requireKeys(top, "", {"scenarios"}, 1)) return f;
        const YAML::Node& map = top.nodes.at("scenarios");
        if (!map.IsMap()) {
          return Failure{top.lines.at("scenarios"),
                         "scenarios: expected a map of name -> scenario, got " + describe(map)};
        }
        for (const auto& kv : map) {
          ScenarioSpec s;
          s.name = kv.first.as<std::string>();
          const std::string p = "scenarios." + s.name;
          Entries e;
          if (auto f =
                  yaml::entries(kv.second, p, lineOf(kv.first, 1),
                                {"world", "vehicle", "standoff_m", "duration_s", "search"}, &e)) {
            return f;
          }
          if (auto f = yaml::requireKeys(e, p, {"world", "standoff_m", "duration_s"},
                                         lineOf(kv.second, 1))) {
            return f;
          }
          std::string world;
          std::string vehicle;
          if (auto f = readText(e, "world", p, &world)) return f;
          if (auto f = readText(e, "vehicle", p, &vehicle)) return f;
          std::string search;
          if (auto f = readText(e, "search", p, &search)) return f;
          if (search == "expanding_square") {
            s.search = control::SearchPattern::kExpandingSquare;
          } else if (!search.empty() && search != "spin") {
            return Failure{e.lines.at("search"),
                           p + ".search: expected spin or expanding_square, got '" + search + "'"};
          }
          if (auto f = readNumber(e, "standoff_m", p, 0.0, &s.standoff_m)) return f;
          if (auto f = readNumber(e, "duration_s", p, 0.0, &s.duration_s)) return f;
          if (!(s.duration_s > 0.0)) {
            return Failure{e.lines.at("duration_s"), p + ".duration_s: must be > 0"};
          }
          s.world_path = resolve(base, world);
          s.vehicle_path = vehicle.empty() ? default_vehicle : resolve(base, vehicle);
          list.push_back(std::move(s));
        }
        return std::nullopt;
      });
  if (err) return *err;
  return list;
}

Result<ScenarioSpec> loadScenario(const std::string& path, const std::string& name) {
  Result<std::vector<ScenarioSpec>> list = loadScenarioList(path);
  if (!list) return list.error();
  std::string have;
  for (const ScenarioSpec& s : *list) {
    if (s.name == name) return s;
    have += (have.empty() ? "" : ", ") + s.name;
  }
  return Error{path + ": no scenario '" + name + "' (have: " + have + ")"};
}

void applyStarbugTuning(auv_homing::ServiceParams& params) {
  control::ControllerConfig& c = params.controller;
  c.surge_pid.output_min = -8.0;
  c.surge_pid.output_max = 8.0;
  c.home.dock_min_surge_n = 5.0;
  c.home.dock_blind_range_m = 1.1;
  c.yaw_pid.kp = 20.0;
  c.yaw_pid.ki = 2.0;
  c.yaw_pid.kd = 12.0;
  // Sway keeps core/control's defaults (kp 10, kd 20, no integral). Tried: ki 2 with kp 20,
  // kd 25: the yaw's integrator already nulls the same error (the bearing), and the two drifted
  // together along what keeps the bearing at 0, a steady sway force with the heading
  // following it: the vehicle orbited the target at 1 degree/s in scenario A until it saw it
  // too obliquely to keep it (lost at 117 s); without the integral, kp 20 / kd 25 docked D
  // 0.083 m off against 0.056 m with the defaults.
}

std::string defaultServiceConfig() {
  return std::string(SSL_SOURCE_DIR) + "/config/auv-homing.yaml";
}

Result<auv_homing::ServiceParams> scenarioParams(const ScenarioSpec& spec,
                                                 const sim::SimConfig& sim, std::uint64_t seed) {
  const std::string path = spec.config_path.empty() ? defaultServiceConfig() : spec.config_path;
  Result<config::ServiceConfig> cfg = config::loadServiceConfig(path);
  if (!cfg) return cfg.error();
  auv_homing::ServiceParams params = auv_homing::serviceParamsOf(*cfg);
  // The target as auv-homing takes it: the configuration's key, else the run's world's.
  if (cfg->target_from_sim) params.target = sim.world.target;
  if (Status s = auv_homing::checkSimWiring(params, sim, sim::SimNodesConfig{}); !s) {
    return s.error().withContext(path);
  }
  params.controller.home.standoff_m = spec.standoff_m;
  params.controller.search.pattern = spec.search;
  // The tracker's own random stream follows the scenario's seed, so seeds differ there too.
  params.tracker.seed = seed;
  return params;
}

Result<RunResult> runScenario(const ScenarioSpec& spec, std::uint64_t seed, const RunOutput& output,
                              const ParamsHook& hook) {
  Result<sim::SimConfig> cfg = sim_io::loadSimConfig(spec.vehicle_path, spec.world_path);
  if (!cfg) return cfg.error();
  const sim::SimConfig& sim_config = *cfg;
  Result<sim::SimWorld> w = sim::SimWorld::create(sim_config, seed);
  if (!w) return w.error().withContext(spec.name);
  auto world = std::make_unique<sim::SimWorld>(std::move(w).value());
  sim::SimTimeClock clock(*world);
  sim::SimNodesConfig nodes;
  sim::SimHal hal(*world, clock, nodes);
  hal::mock::MockGpioInput kill(0, false);
  hal::mock::MockGpioInput leak(0, false);

  Result<auv_homing::ServiceParams> made = scenarioParams(spec, sim_config, seed);
  if (!made) return made.error().withContext(spec.name);
  auv_homing::ServiceParams params = std::move(made).value();
  if (hook) hook(params);
  const auv_homing::ServiceIo io{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr};
  Result<std::unique_ptr<auv_homing::HomingService>> created =
      auv_homing::HomingService::create(params, io, clock.nowNs());
  if (!created) return created.error().withContext(spec.name);
  auv_homing::HomingService& svc = **created;

  RunResult run;
  run.name = spec.name;
  run.seed = seed;
  run.samples.reserve(static_cast<std::size_t>(spec.duration_s * 25.0) + 16);

  std::optional<auv_homing::TelemetryWriter> writer;
  if (!output.dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(output.dir, ec);
    run.csv_path = output.dir + "/" + spec.name + "-seed" + std::to_string(seed) + ".csv";
    auv_homing::TelemetryWriter::Options wo;
    wo.thruster_count = static_cast<int>(params.can.thrusters.count);
    Result<auv_homing::TelemetryWriter> tw = auv_homing::TelemetryWriter::open(run.csv_path, wo);
    if (!tw) return tw.error();
    writer.emplace(std::move(tw).value());
  }

  const std::vector<sim::Distractor>& distractors = sim_config.world.distractors;
  const Eigen::Vector3d nose_body = sim_config.vehicle.vehicle.nose_m;
  const double t0_s = 1e-9 * static_cast<double>(clock.nowNs());
  std::optional<Error> write_error;
  control::HomingState last_state = control::HomingState::kSearch;
  bool first = true;

  auv_homing::RunOptions ro;
  ro.control_rate_hz = 20.0;
  ro.duration_ns = std::llround(spec.duration_s * 1e9);
  ro.on_record = [&](const auv_homing::ControlRecord& r) {
    const sim::Truth truth = world->truth();
    Sample s;
    s.t_s = 1e-9 * static_cast<double>(r.t_ns) - t0_s;
    s.state = r.out.state;
    s.seen = r.out.target_seen;
    s.track = r.track_status;
    s.landmarks = r.landmarks;
    s.confidence = r.confidence;
    s.bearing_est_rad = r.out.bearing_rad;
    s.est_target_body_m = r.target_vehicle_m;
    s.est_face_normal_body = r.face_normal_vehicle;
    s.face_normal_sigma_rad = r.face_normal_sigma_rad;
    s.collision_adc = r.sensors.collision_adc;
    s.wrench = r.out.wrench;
    s.depth_m = r.sensors.depth_m;
    s.depth_demand_m = r.out.depth_demand_m;
    s.target_present = truth.target.present;
    const Eigen::Quaterniond& q = truth.vehicle.q_world_body;
    const Eigen::Vector3d& p = truth.vehicle.p_world_m;
    const Eigen::Vector3d target_world = truth.target.T_world_target.translation();
    s.true_target_body_m = truth.target_in_body_m;
    // The target's z points into the sheet (core/target), so the printed side looks along -z.
    s.true_face_normal_body =
        q.conjugate() * (truth.target.T_world_target.linear() * -Eigen::Vector3d::UnitZ());
    s.true_depth_m = p.z();
    const Eigen::Vector3d x_axis = q * Eigen::Vector3d::UnitX();
    s.true_pitch_rad = std::asin(std::clamp(-x_axis.z(), -1.0, 1.0));
    if (s.target_present) {
      const Eigen::Vector3d d = target_world - p;
      s.true_range_m = std::hypot(d.x(), d.y());
      s.true_bearing_rad = wrapPi(std::atan2(d.y(), d.x()) - heading(q));
      s.nose_to_target_m = truth.nose_to_target_m;
      s.nose_in_target_m = truth.target.T_world_target.inverse() * (p + q * nose_body);
      s.bumper_compression_m = truth.contact.compression_m;
      const Eigen::Vector3d nose_v_world =
          q * (truth.vehicle.v_body_m_s + truth.vehicle.w_body_rad_s.cross(nose_body));
      s.nose_speed_into_board_m_s = nose_v_world.dot(truth.target.T_world_target.linear().col(2));
    }
    if (r.track_status != tracking::TrackStatus::kNoTarget) {
      const double to_target = s.target_present
                                   ? (r.target_vehicle_m - truth.target_in_body_m).norm()
                                   : std::numeric_limits<double>::infinity();
      s.est_error_m = s.target_present ? to_target : kNone;
      for (const sim::Distractor& d : distractors) {
        const Eigen::Vector3d d_body = q.conjugate() * (d.pose.position_world_m - p);
        s.est_to_distractor_m =
            std::min(s.est_to_distractor_m, (r.target_vehicle_m - d_body).norm());
      }
      s.on_distractor =
          !s.target_present || (!distractors.empty() && s.est_to_distractor_m < to_target);
    }
    s.true_current_m_s = truth.current_world_m_s.head<2>();
    s.true_mean_current_m_s = world->current().params().mean_world_m_s.head<2>();
    s.est_current_m_s = r.out.current_world_m_s;
    s.est_current_sigma_m_s = r.out.current_sigma_m_s;
    s.true_vehicle_world_m = p.head<2>();
    s.true_target_world_m = target_world.head<2>();
    s.est_target_valid = r.out.target_position_valid;
    s.est_target_from_vehicle_m = r.out.target_from_vehicle_world_m;
    if (first || s.state != last_state) {
      if (!first) run.changes.push_back(StateChange{s.t_s, last_state, s.state});
      last_state = s.state;
      first = false;
    }
    run.samples.push_back(s);
    if (writer && !write_error) {
      if (Status ws = writer->write(auv_homing::telemetryOf(
              r, std::llround(t0_s * 1e9),
              s.target_present ? std::optional(s.true_target_body_m) : std::nullopt));
          !ws)
        write_error = ws.error();
    }
  };
  std::atomic<bool> stop{false};
  auv_homing::runLockstep(
      svc, clock, [&](std::int64_t dt) { hal.advance(dt); }, ro, stop);
  run.stats = svc.stats();
  if (writer) {
    if (Status cs = writer->close(); !cs && !write_error) write_error = cs.error();
  }
  if (write_error) return *write_error;

  if (output.plots && !run.csv_path.empty()) {
    run.plot_dir = output.dir + "/" + spec.name + "-seed" + std::to_string(seed) + "-plots";
    std::string cmd = "'" + output.plot_script + "' '" + run.csv_path + "' '" + run.plot_dir +
                      "' --title '" + spec.name + " seed " + std::to_string(seed) + "'";
    if (spec.standoff_m > 0.0) cmd += " --standoff " + std::to_string(spec.standoff_m);
    cmd += " > '" + run.plot_dir + ".log' 2>&1";
    const int rc = std::system(cmd.c_str());
    run.plot_status = rc;
  }
  return run;
}

std::optional<double> firstTimeIn(const RunResult& run, control::HomingState state, double t0_s) {
  for (const Sample& s : run.samples) {
    if (s.t_s >= t0_s && s.state == state) return s.t_s;
  }
  return std::nullopt;
}

HoldStats holdStats(const RunResult& run, double t0_s, double t1_s, double standoff_m,
                    double tol_m) {
  HoldStats h;
  double sum2 = 0.0;
  for (const Sample& s : run.samples) {
    if (s.t_s < t0_s || s.t_s > t1_s) continue;
    ++h.window_samples;
    if (s.state == control::HomingState::kHome) ++h.home_samples;
    if (!s.target_present) continue;
    const double e = s.true_range_m - standoff_m;
    ++h.samples;
    h.within += std::abs(e) <= tol_m ? 1 : 0;
    h.worst_m = std::max(h.worst_m, std::abs(e));
    h.worst_bearing_rad = std::max(h.worst_bearing_rad, std::abs(s.true_bearing_rad));
    sum2 += e * e;
  }
  h.rms_m = h.samples > 0 ? std::sqrt(sum2 / h.samples) : 0.0;
  return h;
}

std::optional<DockHold> dockHold(const RunResult& run, double window_s, int contact_adc,
                                 double offset_m) {
  DockHold h;
  h.first = run.samples.size();
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    if (run.samples[i].state == control::HomingState::kDocked) {
      h.first = i;
      break;
    }
  }
  if (h.first == run.samples.size()) return std::nullopt;
  h.t_dock_s = run.samples[h.first].t_s;
  std::size_t touch = h.first;
  for (std::size_t i = 0; i <= h.first; ++i) {
    if (run.samples[i].bumper_compression_m > 0.0) {
      touch = i;
      break;
    }
  }
  for (std::size_t i = 0; i <= touch; ++i) {
    const Sample& s = run.samples[i];
    if (s.t_s >= run.samples[touch].t_s - 0.5) {
      h.contact_speed_m_s = std::max(h.contact_speed_m_s, s.nose_speed_into_board_m_s);
    }
  }
  for (std::size_t i = h.first; i < run.samples.size(); ++i) {
    const Sample& s = run.samples[i];
    if (s.t_s > h.t_dock_s + window_s) break;
    const bool docked = s.state == control::HomingState::kDocked;
    const bool contact = s.collision_adc > contact_adc;
    ++h.samples;
    h.docked += docked ? 1 : 0;
    h.contact += contact ? 1 : 0;
    h.docked_in_contact += docked && contact ? 1 : 0;
    h.centred += s.nose_to_target_m <= offset_m ? 1 : 0;
    h.worst_nose_m = std::max(h.worst_nose_m, s.nose_to_target_m);
    h.min_adc = std::min(h.min_adc, s.collision_adc);
  }
  return h;
}

std::string describeChanges(const RunResult& run) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  for (const StateChange& c : run.changes) {
    o << c.t_s << " s " << control::stateName(c.to) << "; ";
  }
  return o.str();
}

}  // namespace ssl::scenarios
