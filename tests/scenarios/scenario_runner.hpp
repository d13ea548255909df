// Closed-loop scenarios: the homing service run lock-step on the simulator, with the truth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "base/result.hpp"
#include "control/homing_controller.hpp"
#include "homing_service.hpp"
#include "sim/sim_world.hpp"
#include "tracking/track_estimate.hpp"

namespace ssl::scenarios {

// One scenario of sim/scenarios/scenarios.yaml: the world it runs in and what it asks of the
// service. The pass criteria are the tests' (tests/scenarios/scenario_test.cpp).
struct ScenarioSpec {
  std::string name;          // "a_standoff"
  std::string world_path;    // the world file (app/sim_io's format), resolved against the list
  std::string vehicle_path;  // the vehicle file, likewise (default: sim/config/starbug.yaml)
  double standoff_m = 2.0;   // controller.home.standoff_m (0: dock)
  control::SearchPattern search = control::SearchPattern::kSpin;  // controller.search.pattern
  double duration_s = 120.0;
  // The service's configuration (config/auv-homing.yaml's format): the service runs with its
  // parameters, as auv-homing would, whatever the simulated vehicle really is (the world's
  // vehicle_errors; issue 16). Empty: config/auv-homing.yaml, the Starbug's nominal values.
  // Its hal and sim sections are ignored (the scenario's world and vehicle are run); with no
  // `target` key, the scenario world's target is the mission's.
  std::string config_path;
};

// Reads the scenario list: a map `scenarios:` of name -> {world, vehicle?, standoff_m,
// duration_s, search?}; paths relative to the list's folder. Unknown keys are refused; errors say
// "FILE:LINE: field: message".
Result<std::vector<ScenarioSpec>> loadScenarioList(const std::string& path);
// The entry `name` of the list at `path` ("path: no scenario 'x' (have: a, b)").
Result<ScenarioSpec> loadScenario(const std::string& path, const std::string& name);

inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// One controller step, with the simulator's truth at that instant.
struct Sample {
  double t_s = 0.0;
  control::HomingState state = control::HomingState::kSearch;
  bool seen = false;  // the controller took the estimate as a target this step
  tracking::TrackStatus track = tracking::TrackStatus::kNoTarget;
  int landmarks = 0;  // patterns the tracker's last update supports
  double confidence = 0.0;
  double bearing_est_rad = 0.0;  // the controller's bearing (0 when not seen)
  Eigen::Vector3d est_target_body_m = Eigen::Vector3d::Zero();  // the tracker's estimate
  // The face's outward normal the controller was given (body frame) and its sigma (rad;
  // infinite: none).
  Eigen::Vector3d est_face_normal_body = Eigen::Vector3d::Zero();
  double face_normal_sigma_rad = 0.0;
  int collision_adc = 0;                             // as the controller read it (counts)
  control::Wrench wrench = control::Wrench::Zero();  // the controller's demand [X Y Z K M N]
  double depth_m = 0.0;                              // measured (the depth sensor's)
  double depth_demand_m = 0.0;
  // Truth. Range and bearing as the controller defines them (core/control): horizontal, from
  // the vehicle's origin (its CG) to the target's centroid, bearing from the vehicle's x axis
  // in the level frame (> 0: target to the right).
  bool target_present = false;
  double true_range_m = kNone;
  double true_bearing_rad = kNone;
  Eigen::Vector3d true_target_body_m = Eigen::Vector3d::Zero();
  // The face's outward normal (from the printed side towards the viewer), body frame.
  Eigen::Vector3d true_face_normal_body = Eigen::Vector3d::Zero();
  double nose_to_target_m = kNone;  // the nose to the target centroid, 3-D
  double true_depth_m = 0.0;        // the vehicle's CG
  double true_pitch_rad = 0.0;      // nose up > 0
  // The nose in the target's frame (x right, y down on the sheet, z into it): x, y give the
  // docking offset on the board.
  Eigen::Vector3d nose_in_target_m = Eigen::Vector3d::Zero();
  // The bumper against the board (sim::NoseContact): its compression (m, 0 when free) and the
  // nose's speed into the board (m/s, > 0 approaching; along the board's normal).
  double bumper_compression_m = 0.0;
  double nose_speed_into_board_m_s = 0.0;
  // |estimate - true target| and the estimate's distance to the nearest distractor (body
  // frame; inf without distractors). Meaningful when track != kNoTarget.
  double est_error_m = kNone;
  double est_to_distractor_m = std::numeric_limits<double>::infinity();
  // True when the estimate is nearer a distractor than the target (or the target is out).
  bool on_distractor = false;
  // The water current (issue 16): the simulator's, horizontal, at the vehicle (world NED,
  // m/s, gusts included) and its mean, and the controller's estimate and sigma
  // (control::CurrentObserver). The vehicle's and the target's horizontal positions (world,
  // m), and the controller's target from the vehicle (world, dead-reckoned when unseen).
  Eigen::Vector2d true_current_m_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d true_mean_current_m_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d est_current_m_s = Eigen::Vector2d::Zero();
  double est_current_sigma_m_s = 0.0;
  Eigen::Vector2d true_vehicle_world_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d true_target_world_m = Eigen::Vector2d::Zero();
  bool est_target_valid = false;
  Eigen::Vector2d est_target_from_vehicle_m = Eigen::Vector2d::Zero();
};

struct StateChange {
  double t_s = 0.0;
  control::HomingState from = control::HomingState::kSearch;
  control::HomingState to = control::HomingState::kSearch;
};

struct RunResult {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<Sample> samples;
  std::vector<StateChange> changes;
  auv_homing::ServiceStats stats;
  std::string csv_path;  // telemetry log, empty if none was asked for
  std::string plot_dir;  // plots, empty if none
  int plot_status = -1;  // exit status of scripts/plot-telemetry.py (-1: not run)
};

struct RunOutput {
  std::string dir;          // where the CSV (and plots) go; empty: nothing written
  bool plots = false;       // run scripts/plot-telemetry.py on the CSV
  std::string plot_script;  // path of plot-telemetry.py
};

// Changes to the service's parameters before the service is built (tuning experiments).
using ParamsHook = std::function<void(auv_homing::ServiceParams&)>;

// The controller settings the simulated Starbug (sim/config/starbug.yaml) needs over the
// defaults of core/control (tuned on the unit tests' 4-DOF plant). Each is measured in
// docs/architecture.md, Scenarios; the same values belong in the service configuration of a
// simulated run (config/auv-homing.yaml's controller section):
//   surge_pid output +-8 N (was +-30): the hull's Munk moment pitches it nose-up beyond
//     ~0.5 m/s (no pitch authority; 3 cm of metacentric height); at 30 N it reached 26
//     degrees and the target left the image. 8 N gives ~0.47 m/s.
//   home.dock_min_surge_n 5 N (was 10: 0.55 m/s, past the pitch limit).
//   home.dock_blind_range_m 1.1 m (was 0.6): the camera is 0.6 m ahead of the CG; the
//     three patterns leave its view when it is ~0.45 m from the board (range ~1.05 m).
//   yaw_pid kp 20, ki 2, kd 12 (was 8, 0.8, 6): stiffness against the current's push and the
//     hull's Munk yaw moment (with the defaults D docked 0.163 m off, B's bearing reached 3.8
//     degrees instead of 2.1).
void applyStarbugTuning(auv_homing::ServiceParams& params);

// The configuration a scenario runs the service with when its spec names none.
std::string defaultServiceConfig();

// The service's parameters for a scenario: the configuration's (spec.config_path), the
// scenario's stand-off and search pattern, the tracker seeded with `seed`; checked against the
// simulated bus's wiring (checkSimWiring). `sim` is the scenario's vehicle and world.
Result<auv_homing::ServiceParams> scenarioParams(const ScenarioSpec& spec,
                                                 const sim::SimConfig& sim, std::uint64_t seed);

// Builds the simulated world (seed), the SimHal and the service (scenarioParams, then `hook`),
// and runs them lock-step for duration_s (control at 20 Hz, 2 ms ticks), recording every
// controller step with the truth, and the telemetry CSV "<dir>/<name>-seed<seed>.csv".
Result<RunResult> runScenario(const ScenarioSpec& spec, std::uint64_t seed,
                              const RunOutput& output = {}, const ParamsHook& hook = {});

// ---- Summaries over the samples -----------------------------------------------------------

// The first time at or after t0_s the state is `state` (nullopt if never).
std::optional<double> firstTimeIn(const RunResult& run, control::HomingState state,
                                  double t0_s = 0.0);

// Over the samples with t in [t0, t1] and state HOME: how many, how many with the true range
// within tol of the stand-off, the worst |range - stand-off| and its RMS.
struct HoldStats {
  int samples = 0;
  int within = 0;
  double worst_m = 0.0;
  double rms_m = 0.0;
  double worst_bearing_rad = 0.0;  // worst |true bearing|
  int home_samples = 0;            // samples of the window in HOME
  int window_samples = 0;          // samples of the window in any state
};
HoldStats holdStats(const RunResult& run, double t0_s, double t1_s, double standoff_m,
                    double tol_m);

// The dock (issue 16): from the first DOCKED sample, over the next window_s, how many
// samples, how many in DOCKED, with the collision ADC above contact_adc, both, and with the
// nose within offset_m of the target centre; the worst nose offset and the lowest ADC. And
// the contact speed: the nose's fastest speed into the board over the half second before
// the bumper first touched (the bumper's 3 cm take about one control period). nullopt if
// the run never docked.
struct DockHold {
  std::size_t first = 0;  // index of the first DOCKED sample
  double t_dock_s = 0.0;
  double contact_speed_m_s = 0.0;
  int samples = 0;
  int docked = 0;
  int contact = 0;
  int docked_in_contact = 0;
  int centred = 0;
  double worst_nose_m = 0.0;
  int min_adc = 1 << 20;
};
std::optional<DockHold> dockHold(const RunResult& run, double window_s, int contact_adc,
                                 double offset_m);

// A one-line human summary (state changes, first HOME, contact...) for the test log.
std::string describeChanges(const RunResult& run);

}  // namespace ssl::scenarios
