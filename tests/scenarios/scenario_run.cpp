// scenario-run: runs one scenario of sim/scenarios/scenarios.yaml lock-step and prints its
// timeline.
//
// usage: scenario-run NAME [SEED] [--every S] [--out DIR] [--plots] [--list FILE] [--set K=V]...
//                     [--world FILE [--standoff M] [--duration S]] [--current]
//   Prints every state change and, every S seconds (default 1), the state, the truth
//   (range, bearing, nose distance) and the tracker's estimate; writes the telemetry CSV
//   (and the plots) to DIR when given; --set overrides a service parameter (tuning
//   experiments; `--set help` lists them). --world runs a world file that is not in the list
//   (e.g. one scenario-family drew: build/default/scenarios/family/dock_current-9.yaml; stand-off
//   default 0, duration 60 s; scenario-family also sets search.depth=2). --current adds the
//   current observer's report: its error against the simulator's current after the first
//   sighting, and how far the vehicle drifted in each LOST and SEARCH. A tool for looking
//   into a scenario, not a test.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "scenario_runner.hpp"

namespace {

using Setter = std::function<void(ssl::auv_homing::ServiceParams&, double)>;

const std::map<std::string, Setter>& setters() {
  using P = ssl::auv_homing::ServiceParams;
  static const std::map<std::string, Setter> m{
      {"surge.kp", [](P& p, double v) { p.controller.surge_pid.kp = v; }},
      {"surge.ki", [](P& p, double v) { p.controller.surge_pid.ki = v; }},
      {"surge.kd", [](P& p, double v) { p.controller.surge_pid.kd = v; }},
      {"surge.max", [](P& p, double v) { p.controller.surge_pid.output_max = v; }},
      {"surge.min", [](P& p, double v) { p.controller.surge_pid.output_min = v; }},
      {"surge.rate", [](P& p, double v) { p.controller.surge_pid.rate_limit_per_s = v; }},
      {"sway.kp", [](P& p, double v) { p.controller.sway_pid.kp = v; }},
      {"sway.ki", [](P& p, double v) { p.controller.sway_pid.ki = v; }},
      {"sway.kd", [](P& p, double v) { p.controller.sway_pid.kd = v; }},
      {"sway.max",
       [](P& p, double v) {
         p.controller.sway_pid.output_max = v;
         p.controller.sway_pid.output_min = -v;
       }},
      {"yaw.kp", [](P& p, double v) { p.controller.yaw_pid.kp = v; }},
      {"yaw.ki", [](P& p, double v) { p.controller.yaw_pid.ki = v; }},
      {"yaw.kd", [](P& p, double v) { p.controller.yaw_pid.kd = v; }},
      {"depth.kp", [](P& p, double v) { p.controller.depth_pid.kp = v; }},
      {"dock_min_surge", [](P& p, double v) { p.controller.home.dock_min_surge_n = v; }},
      {"blind_range", [](P& p, double v) { p.controller.home.dock_blind_range_m = v; }},
      {"dock_final_range", [](P& p, double v) { p.controller.home.dock_final_range_m = v; }},
      {"dock_contact_speed", [](P& p, double v) { p.controller.home.dock_contact_speed_m_s = v; }},
      {"dock_current_gain",
       [](P& p, double v) { p.controller.home.dock_current_gain_n_per_m = v; }},
      {"dock_speed_gain", [](P& p, double v) { p.controller.home.dock_speed_gain_n_per_m = v; }},
      {"press_surge", [](P& p, double v) { p.controller.docked.press_surge_n = v; }},
      {"docked_action",  // 0 press, 1 stop, 2 hold, 3 back off
       [](P& p, double v) {
         p.controller.docked.action = static_cast<ssl::control::DockedAction>(static_cast<int>(v));
       }},
      {"blind_timeout", [](P& p, double v) { p.controller.home.dock_blind_timeout_s = v; }},
      {"max_bearing_surge",
       [](P& p, double v) { p.controller.home.max_bearing_for_surge_rad = v; }},
      {"track_depth", [](P& p, double v) { p.controller.home.track_target_depth = v != 0.0; }},
      {"search.rate", [](P& p, double v) { p.controller.search.yaw_rate_rad_s = v; }},
      {"search.pattern",  // 0 spin, 1 expanding square
       [](P& p, double v) {
         p.controller.search.pattern =
             static_cast<ssl::control::SearchPattern>(static_cast<int>(v));
       }},
      {"lost.timeout", [](P& p, double v) { p.controller.lost.timeout_s = v; }},
      {"align.dwell", [](P& p, double v) { p.controller.align.dwell_s = v; }},
      {"min_confidence", [](P& p, double v) { p.controller.target.min_confidence = v; }},
      {"motion_sigma", [](P& p, double v) { p.motion_speed_sigma_m_s = v; }},
      {"particles", [](P& p, double v) { p.tracker.num_particles = static_cast<int>(v); }},
      {"loss_timeout", [](P& p, double v) { p.tracker.loss_timeout_s = v; }},
      {"outline_sigma", [](P& p, double v) { p.tracker.outline_sigma = v; }},
      {"full_every", [](P& p, double v) { p.vision.full_frame_every = static_cast<int>(v); }},
      {"identification", [](P& p, double v) { p.identification.enabled = v != 0.0; }},
      {"current.enabled", [](P& p, double v) { p.controller.current.enabled = v != 0.0; }},
      {"lost.return_speed", [](P& p, double v) { p.controller.lost.return_speed_m_s = v; }},
      {"lost.return_range", [](P& p, double v) { p.controller.lost.return_range_m = v; }},
      {"blind_current",
       [](P& p, double v) { p.controller.home.dock_blind_use_current = v != 0.0; }},
      {"search.hold", [](P& p, double v) { p.controller.search.hold_position = v != 0.0; }},
      {"search.depth", [](P& p, double v) { p.controller.search.depths_m = {v}; }},
      {"early_send", [](P& p, double v) { p.can.thrusters.send_on_new_setpoint = v != 0.0; }},
      {"axis_sigma", [](P& p, double v) { p.controller.home.axis_sigma_rad = v; }},
      {"square_to_board", [](P& p, double v) { p.controller.docked.square_to_board = v != 0.0; }},
  };
  return m;
}

// The current observer against the truth: from the first sighting, the estimate's error
// (to the mean current and to the instantaneous one, gusts included) and its sigma at a few
// times, and the mean error over the run's second half; then each LOST and SEARCH episode
// after the first sighting: how far the vehicle went from where it began, and the
// dead-reckoned target's error at its end.
void printCurrentReport(const ssl::scenarios::RunResult& run) {
  const std::vector<ssl::scenarios::Sample>& v = run.samples;
  std::size_t first = 0;
  while (first < v.size() && !v[first].seen) ++first;
  if (first == v.size()) {
    std::printf("current: never seen\n");
    return;
  }
  const double t0 = v[first].t_s;
  std::printf("current: true mean (%.3f %.3f) m/s |%.3f|, first sighting %.1f s\n",
              v[first].true_mean_current_m_s.x(), v[first].true_mean_current_m_s.y(),
              v[first].true_mean_current_m_s.norm(), t0);
  std::size_t k = first;
  for (const double after : {1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 90.0}) {
    while (k < v.size() && v[k].t_s < t0 + after) ++k;
    if (k == v.size()) break;
    const ssl::scenarios::Sample& s = v[k];
    std::printf(
        "current: +%4.0f s %-6s est (%6.3f %6.3f) |err to mean| %.3f |err to now| %.3f sigma "
        "%.3f\n",
        after, ssl::control::stateName(s.state), s.est_current_m_s.x(), s.est_current_m_s.y(),
        (s.est_current_m_s - s.true_mean_current_m_s).norm(),
        (s.est_current_m_s - s.true_current_m_s).norm(), s.est_current_sigma_m_s);
  }
  for (std::size_t i = first; i < v.size();) {
    const ssl::control::HomingState st = v[i].state;
    if (st != ssl::control::HomingState::kLost && st != ssl::control::HomingState::kSearch) {
      ++i;
      continue;
    }
    const std::size_t begin = i;
    double worst = 0.0;
    while (i < v.size() && v[i].state == st) {
      worst = std::max(worst, (v[i].true_vehicle_world_m - v[begin].true_vehicle_world_m).norm());
      ++i;
    }
    const ssl::scenarios::Sample& e = v[i - 1];
    const Eigen::Vector2d to_target = e.true_target_world_m - e.true_vehicle_world_m;
    std::printf(
        "current: %-6s %6.1f-%6.1f s: drift <= %.2f m, ends %.2f m from the target (dead-reckoned "
        "error %.2f m)%s\n",
        ssl::control::stateName(st), v[begin].t_s, e.t_s, worst, to_target.norm(),
        e.est_target_valid ? (e.est_target_from_vehicle_m - to_target).norm() : -1.0,
        i < v.size() ? (std::string(" -> ") + ssl::control::stateName(v[i].state)).c_str() : "");
  }
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::size_t>(std::lround(p * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The face normal the controller was given against the truth, by true range (0.5 m bins):
// the error of its horizontal direction (what the approach on the axis steers by) and of the
// 3-D direction, and the sigma the tracker claimed. Steps with the target seen, in HOME.
void printNormalQuality(const ssl::scenarios::RunResult& run) {
  constexpr double kBinM = 0.5;
  std::map<int, std::vector<double>> horizontal, full, sigma;
  std::map<int, int> within_2sigma;
  for (const ssl::scenarios::Sample& s : run.samples) {
    if (!s.seen || s.state != ssl::control::HomingState::kHome || !s.target_present ||
        !std::isfinite(s.face_normal_sigma_rad)) {
      continue;
    }
    const int bin = static_cast<int>(std::floor(s.true_range_m / kBinM));
    const Eigen::Vector3d& e = s.est_face_normal_body;
    const Eigen::Vector3d& t = s.true_face_normal_body;
    const double h = std::remainder(std::atan2(e.y(), e.x()) - std::atan2(t.y(), t.x()), 2 * M_PI);
    const double f = std::acos(std::clamp(e.normalized().dot(t.normalized()), -1.0, 1.0));
    horizontal[bin].push_back(std::abs(h) * 180.0 / M_PI);
    full[bin].push_back(f * 180.0 / M_PI);
    sigma[bin].push_back(s.face_normal_sigma_rad * 180.0 / M_PI);
    within_2sigma[bin] += f <= 2.0 * s.face_normal_sigma_rad ? 1 : 0;
  }
  if (horizontal.empty()) return;
  std::printf(
      "normal (HOME, seen): range m | steps | horizontal error deg p50 p90 | 3-D p50 p90 |"
      " sigma deg p50 | 3-D error <= 2 sigma\n");
  for (const auto& [bin, h] : horizontal) {
    std::printf("normal %4.1f-%4.1f | %4zu | %5.2f %5.2f | %5.2f %5.2f | %5.2f | %3.0f%%\n",
                bin * kBinM, (bin + 1) * kBinM, h.size(), percentile(h, 0.5), percentile(h, 0.9),
                percentile(full[bin], 0.5), percentile(full[bin], 0.9), percentile(sigma[bin], 0.5),
                100.0 * within_2sigma[bin] / static_cast<double>(h.size()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ssl;
  std::vector<std::pair<Setter, double>> sets;
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: scenario-run NAME [SEED] [--every S] [--out DIR] [--plots] [--list F]\n");
    return 2;
  }
  std::string name = argv[1];
  std::uint64_t seed = 1;
  double every_s = 1.0;
  scenarios::RunOutput out;
  std::string list = std::string(SSL_SOURCE_DIR) + "/sim/scenarios/scenarios.yaml";
  std::string world;
  double standoff_m = 0.0;
  double duration_s = 60.0;
  bool current_report = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--every" && i + 1 < argc) {
      every_s = std::atof(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out.dir = argv[++i];
    } else if (a == "--plots") {
      out.plots = true;
    } else if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      const auto it = setters().find(kv.substr(0, eq));
      if (eq == std::string::npos || it == setters().end()) {
        std::fprintf(stderr, "scenario-run: --set KEY=VALUE, KEY one of:");
        for (const auto& [k, f] : setters()) std::fprintf(stderr, " %s", k.c_str());
        std::fprintf(stderr, "\n");
        return 2;
      }
      sets.emplace_back(it->second, std::atof(kv.c_str() + eq + 1));
    } else if (a == "--list" && i + 1 < argc) {
      list = argv[++i];
    } else if (a == "--world" && i + 1 < argc) {
      world = argv[++i];
    } else if (a == "--standoff" && i + 1 < argc) {
      standoff_m = std::atof(argv[++i]);
    } else if (a == "--duration" && i + 1 < argc) {
      duration_s = std::atof(argv[++i]);
    } else if (a == "--current") {
      current_report = true;
    } else {
      seed = std::strtoull(a.c_str(), nullptr, 10);
    }
  }
  out.plot_script = std::string(SSL_SOURCE_DIR) + "/scripts/plot-telemetry.py";
  Result<scenarios::ScenarioSpec> spec =
      world.empty() ? scenarios::loadScenario(list, name) : Result<scenarios::ScenarioSpec>([&] {
        scenarios::ScenarioSpec w;
        w.name = name;
        w.world_path = world;
        w.vehicle_path = std::string(SSL_SOURCE_DIR) + "/sim/config/starbug.yaml";
        w.standoff_m = standoff_m;
        w.duration_s = duration_s;
        return w;
      }());
  if (!spec) {
    std::fprintf(stderr, "scenario-run: %s\n", spec.error().message.c_str());
    return 2;
  }
  Result<scenarios::RunResult> run =
      scenarios::runScenario(*spec, seed, out, [&](auv_homing::ServiceParams& p) {
        for (const auto& [f, v] : sets) f(p, v);
      });
  if (!run) {
    std::fprintf(stderr, "scenario-run: %s\n", run.error().message.c_str());
    return 1;
  }
  double next_s = 0.0;
  std::size_t change = 0;
  for (const scenarios::Sample& s : run->samples) {
    while (change < run->changes.size() && run->changes[change].t_s <= s.t_s) {
      std::printf("%7.2f  -> %s\n", run->changes[change].t_s,
                  control::stateName(run->changes[change].to));
      ++change;
    }
    if (s.t_s + 1e-9 < next_s) continue;
    next_s += every_s;
    std::printf(
        "%7.2f %-6s %s range %5.2f brg %6.1f nose %5.2f | %-9s lm %d conf %.2f est (%5.2f %5.2f "
        "%5.2f) true (%5.2f %5.2f %5.2f) err %5.2f%s adc %d | depth %.2f/%.2f true %.2f pitch %.1f "
        "X %.1f Y %.1f Z %.1f N %.1f | nose on board (%.3f %.3f %.3f) bumper %.3f\n",
        s.t_s, control::stateName(s.state), s.target_present ? "T" : "-", s.true_range_m,
        s.true_bearing_rad * 180.0 / M_PI, s.nose_to_target_m, tracking::toString(s.track),
        s.landmarks, s.confidence, s.est_target_body_m.x(), s.est_target_body_m.y(),
        s.est_target_body_m.z(), s.true_target_body_m.x(), s.true_target_body_m.y(),
        s.true_target_body_m.z(), s.est_error_m, s.on_distractor ? " ON-DISTRACTOR" : "",
        s.collision_adc, s.depth_m, s.depth_demand_m, s.true_depth_m,
        s.true_pitch_rad * 180.0 / M_PI, s.wrench[0], s.wrench[1], s.wrench[2], s.wrench[5],
        s.nose_in_target_m.x(), s.nose_in_target_m.y(), s.nose_in_target_m.z(),
        s.bumper_compression_m);
  }
  // Summary: docking (first DOCKED step) or the stand-off (from 10 s after the range first
  // came within 0.2 m of it, in HOME).
  for (const scenarios::Sample& s : run->samples) {
    if (s.state == control::HomingState::kDocked) {
      std::printf("summary: DOCKED at %.2f s, ADC %d, nose to target centre %.3f m\n", s.t_s,
                  s.collision_adc, s.nose_to_target_m);
      // The 10 s after it (the scenario tests' hold) and the contact speed.
      const std::optional<scenarios::DockHold> h = scenarios::dockHold(*run, 10.0, 300, 0.1);
      std::printf(
          "summary: contact speed %.2f m/s; 10 s from the dock: %d/%d DOCKED, %d in "
          "contact, nose <= %.3f m\n",
          h->contact_speed_m_s, h->docked, h->samples, h->contact, h->worst_nose_m);
      break;
    }
  }
  if (spec->standoff_m > 0.0) {
    double reach = -1.0;
    for (const scenarios::Sample& s : run->samples) {
      if (s.state == control::HomingState::kHome && s.target_present &&
          std::abs(s.true_range_m - spec->standoff_m) <= 0.2) {
        reach = s.t_s;
        break;
      }
    }
    if (reach >= 0.0) {
      const scenarios::HoldStats h =
          scenarios::holdStats(*run, reach + 10.0, run->samples.back().t_s, spec->standoff_m, 0.2);
      std::printf(
          "summary: in the band at %.2f s; from %.2f s: |range - %.1f| <= %.3f m (RMS %.3f), "
          "|bearing| <= %.2f deg, in HOME %d/%d\n",
          reach, reach + 10.0, spec->standoff_m, h.worst_m, h.rms_m,
          h.worst_bearing_rad * 180.0 / M_PI, h.home_samples, h.window_samples);
    } else {
      std::printf("summary: the stand-off band was never reached in HOME\n");
    }
  }
  if (current_report) printCurrentReport(*run);
  printNormalQuality(*run);
  const auv_homing::ServiceStats& st = run->stats;
  std::printf("frames %llu (full %llu, ROI %llu, three %llu), detect errors %llu\n",
              static_cast<unsigned long long>(st.frames),
              static_cast<unsigned long long>(st.full_frames),
              static_cast<unsigned long long>(st.roi_frames),
              static_cast<unsigned long long>(st.frames_with_three),
              static_cast<unsigned long long>(st.detect_errors));
  if (!run->csv_path.empty()) std::printf("telemetry: %s\n", run->csv_path.c_str());
  if (run->plot_status >= 0)
    std::printf("plots: %s (status %d)\n", run->plot_dir.c_str(), run->plot_status);
  return 0;
}
