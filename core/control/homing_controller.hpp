// HomingController: the SEARCH / ALIGN / HOME / DOCKED / LOST / SAFE state machine and its
// control laws, from sensor values and the tracker's estimate to thruster commands.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "base/result.hpp"
#include "control/controller_config.hpp"
#include "control/current_observer.hpp"
#include "control/failsafe.hpp"
#include "control/pid.hpp"
#include "control/thruster_allocator.hpp"
#include "control/tunable_param.hpp"
#include "control/wrench.hpp"

namespace ssl::control {

enum class HomingState : std::uint8_t { kSearch, kAlign, kHome, kDocked, kLost, kSafe };

// "SEARCH", "ALIGN"... (telemetry).
const char* stateName(HomingState state);

// The tracker's estimate as the controller needs it.
enum class TrackStatus : std::uint8_t {
  kNone,      // no target (never seen, or the tracker gave up)
  kTracking,  // p_vehicle_target_m is an estimate of the target now
};

struct TargetEstimate {
  TrackStatus status = TrackStatus::kNone;
  // Target centre in the vehicle frame (x forward, y right, z down), m.
  Eigen::Vector3d p_vehicle_target_m = Eigen::Vector3d::Zero();
  double confidence = 0.0;  // [0, 1]
  std::int64_t t_ns = 0;    // time the estimate refers to (controller clock)
  // The target's printed face: its outward normal (unit, vehicle frame), pointing from the
  // face towards the side it is printed on (a vehicle squarely in front of it reads about
  // (-1, 0, 0)), and the 1-sigma uncertainty of its direction (rad; infinite: no
  // orientation, the normal is not to be used). From the tracker's q_vehicle_target and the
  // tilt block of its rotation covariance (see tracking::TrackEstimate).
  Eigen::Vector3d n_vehicle_face = Eigen::Vector3d::Zero();
  double normal_sigma_rad = std::numeric_limits<double>::infinity();
};

// IMU attitude (ZYX Euler: yaw about down, then pitch, then roll; rad) and body rates (rad/s).
struct Attitude {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
  double pitch_rate_rad_s = 0.0;
  double roll_rate_rad_s = 0.0;
  std::int64_t t_ns = kNeverNs;  // when it was sampled
};

struct ControllerInputs {
  std::int64_t now_ns = 0;  // this step's time (monotonic)
  TargetEstimate target;
  Attitude attitude;
  double depth_m = 0.0;  // positive down
  std::int64_t depth_t_ns = kNeverNs;
  int collision_adc = 0;                // frontal collision sensor, raw ADC counts
  std::int64_t camera_t_ns = kNeverNs;  // last frame received (whatever it showed)
  bool kill_switch = false;
  std::int64_t kill_switch_t_ns = kNeverNs;
  bool leak = false;
  std::int64_t leak_t_ns = kNeverNs;
  bool can_bus_off = false;
  std::int64_t esc_t_ns = kNeverNs;  // the oldest of the ESCs' last esc.Status
};

struct ControllerOutput {
  HomingState state = HomingState::kSafe;
  Wrench wrench = Wrench::Zero();    // demand [X Y Z K M N] before allocation
  Wrench achieved = Wrench::Zero();  // what the thruster commands produce (B u)
  ThrusterCommands thrusters = ThrusterCommands::Zero();  // [-1, 1]
  int thruster_count = 0;
  bool saturated = false;  // the allocation had to scale the demand
  double yaw_demand_rad = 0.0;
  double depth_demand_m = 0.0;
  // Target relative to the level vehicle frame (heading-aligned, horizontal), when seen.
  bool target_seen = false;
  double bearing_rad = 0.0;  // atan2(y, x): > 0 target to the right
  double range_m = 0.0;      // horizontal range
  std::uint32_t search_depth_index = 0;
  double time_in_state_s = 0.0;
  FailsafeStatus failsafe;
  // The current observer (CurrentObserver): the water current (world NED, m/s) and its
  // sigma; the target from the vehicle (world NED, m), measured or dead-reckoned, when
  // target_position_valid (a target was seen since the start).
  Eigen::Vector2d current_world_m_s = Eigen::Vector2d::Zero();
  double current_sigma_m_s = 0.0;
  bool target_position_valid = false;
  Eigen::Vector2d target_from_vehicle_world_m = Eigen::Vector2d::Zero();
  double target_position_sigma_m = 0.0;
};

// The homing controller. create() validates the configuration and builds the allocator;
// step() runs one control period (no allocation, no exceptions, no clock: time comes in
// ControllerInputs::now_ns).
//
// States (the paper's three, and what a real vehicle needs):
//   SEARCH  spin about z at search.yaw_rate_rad_s, stepping through search.depths_m after
//           each full turn or on a timer; with search.pattern expanding_square, timed legs
//           between spins. With search.hold_position and a known current, the spins hold
//           their position against it and the legs are made good over the ground. -> ALIGN when the
//           target is seen; SAFE (abort) after search.give_up_s.
//   ALIGN   yaw towards the target centre; depth follows the target (home.track_target_depth).
//           -> HOME after |bearing| <= align.tolerance_rad for align.dwell_s; -> LOST once
//           the target has been unseen for target.lost_grace_s (meanwhile as LOST).
//   HOME    keep yawing at the target, sway to centre it, surge to hold home.standoff_m
//           (0: DOCK, approach with at least home.dock_min_surge_n until contact).
//           -> DOCKED when collision_adc > docked.collision_threshold_adc; -> LOST.
//   DOCKED  docked.action: press (the default: keep the bumper on the board with
//           docked.press_surge_n, heading and depth held, no sway), stop, hold,
//           or back off then hold. Stays until reset(), a failsafe, or (press only) contact
//           lost for more than docked.contact_loss_s -> LOST, backing off first.
//   LOST    steer back to the target's dead-reckoned position (CurrentObserver), heading at
//           it, to lost.return_range_m from it, crabbing into the estimated current; without
//           a settled current or a position (or its sigma too large) hold heading and depth,
//           no surge/sway (after
//           a lost dock: reverse for docked.backoff_s first). -> ALIGN if seen again;
//           -> SEARCH after lost.timeout_s.
//   SAFE    a failsafe tripped (see Failsafe for the precedence): thrusters zero (kill: at
//           once, every command exactly 0) or surface (up-thrust). -> SEARCH when every cause
//           has cleared (a latched one needs clearFailsafeLatches()).
// The depth-limit failsafe does not change the state: the heave demand becomes an ascent.
class HomingController {
 public:
  static Result<HomingController> create(const ControllerConfig& config);

  ControllerOutput step(const ControllerInputs& in);

  // Latches SAFE with failsafe.abort_action from the next step.
  void abort() { failsafe_.abort(); }
  // Clears the failsafe's latches (an operator's decision); the controller leaves SAFE at
  // the next step if no condition is still present.
  void clearFailsafeLatches() { failsafe_.clearLatched(); }
  // Back to the initial state (SEARCH from the first depth; failsafe latches kept).
  void reset();
  // A live tuning (DroneCAN param.GetSet): the parameter takes `value` from the next step,
  // the PIDs keep their state. The caller checks the value against tunableRange() and
  // tunableSpec().safe_live; nothing is allocated.
  void setTunable(TunableParam p, double value);

  [[nodiscard]] HomingState state() const { return state_; }
  [[nodiscard]] const ControllerConfig& config() const { return config_; }
  [[nodiscard]] const ThrusterAllocator& allocator() const { return allocator_; }
  [[nodiscard]] const CurrentObserver& currentObserver() const { return observer_; }

 private:
  HomingController(const ControllerConfig& config, const ThrusterAllocator& allocator);

  // The target as this step sees it, in the level frame (see step()).
  struct TargetView {
    bool seen = false;
    double bearing_rad = 0.0;
    double range_m = 0.0;  // horizontal
    double lateral_m = 0.0;
    double target_depth_m = 0.0;
    std::int64_t t_ns = 0;  // the estimate's time
    // The target's axis (the line through its centre along the face normal), when the face
    // is usable (a finite sigma, roughly vertical, its printed side towards the vehicle):
    // the vehicle's offset from it along the level y (m, > 0: the axis is to the right), the
    // board's inward normal (the face's reversed) as a bearing in the level frame (rad), and
    // the normal's sigma (rad, infinite without one).
    bool face_valid = false;
    double axis_lateral_m = 0.0;
    double face_bearing_rad = 0.0;
    double face_sigma_rad = std::numeric_limits<double>::infinity();
    double view_angle_rad = 0.0;  // between the face normal and the line to the vehicle
  };
  // What a state asks of the thrusters this step, besides the yaw and depth demands.
  struct StateDemand {
    double surge_n = 0.0;
    double sway_n = 0.0;
    bool thrusters_off = false;  // every command exactly 0
    bool heave_fixed = false;    // heave set directly (surface), not by the depth PID
    double fixed_heave_n = 0.0;
  };

  [[nodiscard]] TargetView viewOf(const ControllerInputs& in) const;
  // The target's axis in the view (p_level: the target centre in the level frame).
  static void axisOf(const ControllerInputs& in, const Eigen::Vector3d& p_level, TargetView& v);
  [[nodiscard]] double clampDepth(double depth_m) const;

  // Transitions out of each state (at most one per step).
  void leaveSearch(const TargetView& v, std::int64_t now_ns, double yaw_rad);
  void leaveAlign(const TargetView& v, std::int64_t now_ns, double yaw_rad);
  void leaveHome(const TargetView& v, const ControllerInputs& in, double yaw_rad);
  void leaveDocked(const ControllerInputs& in, double yaw_rad);
  void leaveLost(const TargetView& v, std::int64_t now_ns, double yaw_rad);

  // The control law of each state.
  StateDemand runSearch(std::int64_t now_ns, double yaw_rad, double dt_s);
  StateDemand runAlign(const TargetView& v, double yaw_rad);
  StateDemand runHome(const TargetView& v, double yaw_rad, double dt_s);
  // The last stretch's speed governor: the surge force capped to hold the closing speed.
  double governSurge(const TargetView& v, double surge_n, double dt_s);
  // HOME: the lateral offset the sway loop regulates: the axis's (weighted by the normal's
  // certainty and the viewing angle, ramped) or else the target's offset from the x axis.
  // learnBoard(): the board's heading for DOCKED.
  double lateralOffset(const TargetView& v, double dt_s);
  double dockHoldRange(const TargetView& v, double dt_s);
  void learnBoard(const TargetView& v, double yaw_rad, double dt_s);
  StateDemand runDocked(double time_in_state_s, double yaw_rad);
  // DOCKED (press, square to the board): the press along the board's normal and the learnt
  // along-board force, the heading square to the board.
  StateDemand pressSquare(double yaw_rad);
  StateDemand runLost(std::int64_t now_ns, double yaw_rad);
  // The surge and sway forces (N, within the surge and sway PIDs' limits) that move the
  // vehicle over the ground at v_ground_world (NED, m/s) in the observer's current, at
  // heading yaw_rad, in steady state.
  [[nodiscard]] Eigen::Vector2d forceForGroundVelocity(const Eigen::Vector2d& v_ground_world,
                                                       double yaw_rad) const;
  // HOME, docking blind (home.dock_blind_use_current): heading at the dead-reckoned target and
  // the sway that cancels the current's cross component, when the current is known.
  void steerBlindWithCurrent(double yaw_rad, StateDemand* d);
  // SEARCH: the surge and sway forces that hold hold_point_ (or, its position unknown, only
  // cancel the current); zero without a known current or position.
  Eigen::Vector2d searchHoldForce(double yaw_rad);
  // Feeds the observer this step's motion and, when new, the tracker's estimate.
  void updateObserver(const TargetView& v, const ControllerInputs& in, double dt_s);
  [[nodiscard]] StateDemand runSafe(const FailsafeStatus& fs) const;

  // The step's transition and the control law of the state it ends in.
  void transition(const TargetView& view, const ControllerInputs& in, const FailsafeStatus& fs);
  StateDemand runState(const TargetView& view, const FailsafeStatus& fs, std::int64_t now_ns,
                       double yaw_rad, double dt_s, double time_in_state_s);

  // The line of sight's turn rate, fed forward to the yaw PID.
  void updateLosRate(const TargetView& v, const ControllerInputs& in);

  // ALIGN, HOME: true once the target has been unseen for target.lost_grace_s.
  bool graceOver(bool seen, std::int64_t now_ns);

  void enter(HomingState s, std::int64_t now_ns, double yaw_rad);
  void resetPids();

  ControllerConfig config_;
  ThrusterAllocator allocator_;
  Failsafe failsafe_;
  Pid yaw_pid_;
  Pid depth_pid_;
  Pid surge_pid_;
  Pid sway_pid_;

  HomingState state_ = HomingState::kSearch;
  bool started_ = false;
  std::int64_t last_ns_ = 0;
  std::int64_t state_since_ns_ = 0;
  double yaw_demand_rad_ = 0.0;
  double depth_demand_m_ = 0.0;
  // The last step's heave demand over the depth PID's limit (+ down), 0 when the thrusters
  // were off or surfacing: the failsafe's depth_stuck evidence.
  double heave_demand_fraction_ = 0.0;
  // SEARCH
  bool transit_ = false;          // on a leg of the expanding square (else spinning)
  double stop_turned_rad_ = 0.0;  // measured yaw turned at this stop
  int leg_index_ = 0;             // legs done since SEARCH was entered
  double leg_heading_rad_ = 0.0;
  std::int64_t leg_until_ns_ = 0;
  std::uint32_t depth_index_ = 0;
  double turned_rad_ = 0.0;  // measured yaw turned since the last depth step
  double last_yaw_rad_ = 0.0;
  std::int64_t depth_step_ns_ = 0;
  // ALIGN, HOME: the target unseen since (TargetConfig::lost_grace_s).
  std::int64_t unseen_since_ns_ = 0;
  bool unseen_ = false;
  // ALIGN
  std::int64_t aligned_since_ns_ = 0;
  bool aligned_ = false;
  // HOME
  double last_surge_n_ = 0.0;     // the surge force of the last step with the target seen
  double closest_range_m_ = 0.0;  // the closest range seen since entering HOME
  std::int64_t blind_since_ns_ = 0;
  bool blind_ = false;
  // HOME (dock): the closing speed (m/s, filtered, from the estimates' ranges) and the surge
  // cap of the last stretch's speed governor (infinite until it acts).
  double closing_speed_m_s_ = 0.0;
  double closing_range_m_ = 0.0;
  std::int64_t closing_t_ns_ = 0;
  bool closing_valid_ = false;
  double surge_cap_n_ = 0.0;
  // HOME (dock), DOCKED: the sway force learnt against the cross current in the last stretch.
  double current_sway_n_ = 0.0;
  double speed_integral_n_ = 0.0;

  // HOME: the axis law's weight in [0, 1] (ramped) and its integral (N).
  double axis_weight_ = 0.0;
  double axis_integral_n_ = 0.0;
  double last_axis_lateral_m_ = 0.0;
  double axis_wait_s_ = 0.0;
  double axis_rate_m_s_ =
      0.0;  // the axis offset's rate, filtered  // docking: time spent waiting to reach the axis
  // HOME (dock), DOCKED: the board's inward normal as a world heading (rad, IMU yaw frame),
  // filtered over the last stretch's steps with a sure normal.
  bool board_valid_ = false;
  double board_yaw_rad_ = 0.0;

  // DOCKED (press): the last step with the ADC above the threshold.
  std::int64_t contact_ns_ = 0;
  // LOST
  std::int64_t lost_since_ns_ = 0;
  std::int64_t backoff_until_ns_ = 0;  // reversing until then (after a lost dock)
  // ALIGN, HOME: the line of sight's turn rate (world frame, rad/s), low-pass filtered, fed
  // forward to the yaw PID (see step()).
  double los_rate_rad_s_ = 0.0;
  double last_bearing_rad_ = 0.0;
  std::int64_t last_estimate_ns_ = 0;
  bool los_valid_ = false;

  // The water current and the vehicle's position relative to the target (LOST, SEARCH).
  CurrentObserver observer_;
  Wrench last_achieved_ = Wrench::Zero();  // what the last step's thrusters produced
  std::int64_t observed_t_ns_ = 0;         // the last estimate fed to the observer
  bool observed_ = false;
  // SEARCH: the position held (relative to the target, world NED, m).
  Eigen::Vector2d hold_point_ = Eigen::Vector2d::Zero();
  bool hold_valid_ = false;
};

}  // namespace ssl::control
