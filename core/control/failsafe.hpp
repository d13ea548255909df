// Failsafe: the vehicle's safety conditions, their timeouts, latches and precedence.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "base/result.hpp"
#include "control/depth_stuck_monitor.hpp"

namespace ssl::control {

// What the vehicle does when it gives up: thrusters off (a positively buoyant vehicle then
// floats up), or thrust up to the surface.
enum class SafeAction : std::uint8_t { kStop, kSurface };

// Each condition the failsafe watches; bit flags in FailsafeStatus.
enum FailsafeReason : std::uint32_t {
  kReasonNone = 0,
  kReasonKillSwitch = 1U << 0,        // the kill switch is asserted
  kReasonKillSwitchSilent = 1U << 1,  // the kill switch input has not been read for too long
  kReasonCanBusOff = 1U << 2,         // the thruster bus is off (or has not been back long)
  kReasonLeak = 1U << 3,              // the leak sensor reports water
  kReasonLeakSilent = 1U << 4,        // the leak sensor has not reported for too long
  kReasonImuSilent = 1U << 5,
  kReasonDepthSilent = 1U << 6,
  kReasonCameraSilent = 1U << 7,
  kReasonMissionTime = 1U << 8,      // the mission time limit passed
  kReasonAbort = 1U << 9,            // abort() was called (operator or mission logic)
  kReasonDepthLimit = 1U << 10,      // deeper than the depth limit (until back above, hysteresis)
  kReasonEscSilent = 1U << 11,       // an ESC has not reported (esc.Status) for too long
  kReasonDepthStuck = 1U << 12,      // the depth reading does not move while the thrusters push
  kReasonDeadlineMisses = 1U << 13,  // the control loop missed max_missed_deadlines in a row
};

// Short name of one reason ("kill_switch", "leak"...), for logs and telemetry.
const char* reasonName(std::uint32_t reason);

// What the controller must do, in decreasing precedence.
enum class FailsafeAction : std::uint8_t {
  kNone,         // carry on
  kAscend,       // depth limit: carry on but thrust up until back above the limit
  kSafeSurface,  // SAFE state, thrusting to the surface
  kSafeStop,     // SAFE state, thrusters off
  kKill,         // SAFE state, thrusters off at once (no rate limit), latched
};

struct FailsafeConfig {
  // An input silent for longer than its timeout (s) trips its condition. Measured from
  // start() for an input never received, so a sensor that never comes up trips too.
  double imu_timeout_s = 0.5;
  double depth_timeout_s = 1.0;
  double camera_timeout_s = 1.0;
  double switch_timeout_s = 1.0;  // the kill switch and leak sensor inputs
  // An ESC whose esc.Status is older than this (s) trips esc_silent: unpowered, crashed or
  // cut off, it may hold its last command (or none) whatever is sent. 0: not watched, for
  // ESCs that do not report (esc.Status is optional in DroneCAN).
  double esc_timeout_s = 0.0;
  // Deeper than this (m) -> ascend; back to normal above max_depth_m - hysteresis.
  double max_depth_m = 20.0;
  double depth_hysteresis_m = 0.5;
  double mission_time_limit_s = 0.0;  // 0: no limit
  SafeAction mission_time_action = SafeAction::kSurface;
  // What a silent IMU, depth sensor or camera leads to, and whether it latches (a sensor that
  // went silent once is suspect) or clears when the input comes back.
  SafeAction sensor_silent_action = SafeAction::kStop;
  bool latch_sensor_silence = true;
  SafeAction abort_action = SafeAction::kSurface;
  // The CAN bus must be back (not bus-off) this long (s) before the condition clears.
  double can_recovery_s = 1.0;
  // A stuck depth sensor (DepthStuckMonitor): the reading within depth_stuck_epsilon_m for
  // depth_stuck_s while the heave demand stayed above depth_stuck_min_demand of its limit,
  // one way. 0 s: not watched. Leads to sensor_silent_action, always latched: SAFE takes the
  // demand away, and with it the evidence, so an unlatched trip would re-arm and repeat.
  double depth_stuck_s = 3.0;
  double depth_stuck_epsilon_m = 0.02;
  double depth_stuck_min_demand = 0.5;
  // The control loop starved of CPU: this many control periods in a row passed without a
  // step (a gap of (N + 1) periods: 300 ms at 20 Hz for 5). Meanwhile the CAN thread has
  // sent zero since the thrusters' setpoint timeout (hal ThrustersConfig, 200 ms) and, if it
  // was starved too, the ESCs stopped on their own command timeout. Leads to
  // sensor_silent_action, latched like a silent sensor (latch_sensor_silence): a loop that
  // could not run is as suspect as a sensor that went quiet. 0: not watched.
  int max_missed_deadlines = 5;
};

// Checks every field; messages are "failsafe.field: ...".
Status validateFailsafe(const FailsafeConfig& config);

inline constexpr std::int64_t kNeverNs = std::numeric_limits<std::int64_t>::min();

// The inputs, sampled by the caller at each step: values and the time (ns, the controller's
// clock) each was last received, kNeverNs if never.
struct FailsafeInputs {
  bool kill_switch = false;  // true: kill asserted
  std::int64_t kill_switch_t_ns = kNeverNs;
  bool leak = false;  // true: water detected
  std::int64_t leak_t_ns = kNeverNs;
  bool can_bus_off = false;  // the thruster bus driver reports bus-off (or the link is down)
  std::int64_t imu_t_ns = kNeverNs;
  std::int64_t depth_t_ns = kNeverNs;
  double depth_m = 0.0;
  std::int64_t camera_t_ns = kNeverNs;  // last frame received (detection or not)
  std::int64_t esc_t_ns = kNeverNs;     // the oldest of the ESCs' last esc.Status
  // The controller's heave demand of its previous step over the depth controller's limit,
  // signed (+ down), 0 when it demanded none (SAFE): the depth_stuck evidence.
  double heave_demand_fraction = 0.0;
  // Control periods that passed without a step before this one (the controller counts them
  // from its own step times): 0 when on time.
  int missed_deadlines = 0;
};

struct FailsafeStatus {
  FailsafeAction action = FailsafeAction::kNone;
  std::uint32_t cause = kReasonNone;    // the reason that decided `action`
  std::uint32_t active = kReasonNone;   // every reason active this step (latched ones included)
  std::uint32_t latched = kReasonNone;  // reasons that stay until clearLatched()
};

// Watches the inputs and decides the action. Precedence, highest first (the first active
// reason decides; the others are still reported in `active`):
//   1. kill switch asserted or silent  -> kKill (latched): nothing may override it
//   2. CAN bus-off                      -> kSafeStop, clears can_recovery_s after the bus is
//                                          back: thrusters cannot be commanded meanwhile, and
//                                          zero is what they must get when it returns
//   3. leak, or leak sensor silent      -> kSafeSurface (latched): water does not go away
//   4. abort()                          -> abort_action (latched)
//   5. IMU, depth, camera or an ESC silent -> sensor_silent_action (latched if configured);
//      depth stuck                     -> sensor_silent_action (always latched)
//      control deadlines missed        -> sensor_silent_action (latched if configured)
//   6. mission time limit               -> mission_time_action (latched)
//   7. depth limit                      -> kAscend (clears with hysteresis)
// Pure: time is passed in; no allocation.
class Failsafe {
 public:
  Failsafe() = default;
  explicit Failsafe(const FailsafeConfig& config) : config_(config) {}

  // Arms the failsafe: the mission clock and the silence of never-received inputs count from
  // `now_ns`. update() arms itself at its first call if start() was not called.
  void start(std::int64_t now_ns);

  FailsafeStatus update(std::int64_t now_ns, const FailsafeInputs& in);

  // Latches an abort (SAFE with abort_action) at the next update().
  void abort() { latched_ |= kReasonAbort; }

  // Clears the latched reasons (an operator's decision, e.g. after the kill switch was
  // released and checked); conditions still present trip again at the next update().
  void clearLatched() { latched_ = kReasonNone; }

  [[nodiscard]] const FailsafeStatus& status() const { return status_; }
  [[nodiscard]] const FailsafeConfig& config() const { return config_; }

 private:
  [[nodiscard]] bool silent(std::int64_t now_ns, std::int64_t t_ns, double timeout_s) const;

  FailsafeConfig config_;
  // Built from config_ (declared before it).
  DepthStuckMonitor depth_stuck_{DepthStuckConfig{
      config_.depth_stuck_s, config_.depth_stuck_epsilon_m, config_.depth_stuck_min_demand}};
  bool started_ = false;
  std::int64_t start_ns_ = 0;
  std::uint32_t latched_ = kReasonNone;
  bool depth_limited_ = false;
  bool bus_was_off_ = false;
  std::int64_t bus_back_ns_ = kNeverNs;
  FailsafeStatus status_;
};

}  // namespace ssl::control
