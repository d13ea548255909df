// Failsafe: timeouts, latches, CAN recovery, depth-limit hysteresis and the precedence.
#include "control/failsafe.hpp"

#include <cmath>

#include "control/field_checks.hpp"

namespace ssl::control {
namespace {

FailsafeAction safe(SafeAction a) {
  return a == SafeAction::kSurface ? FailsafeAction::kSafeSurface : FailsafeAction::kSafeStop;
}

}  // namespace

const char* reasonName(std::uint32_t reason) {
  switch (reason) {
    case kReasonNone:
      return "none";
    case kReasonKillSwitch:
      return "kill_switch";
    case kReasonKillSwitchSilent:
      return "kill_switch_silent";
    case kReasonCanBusOff:
      return "can_bus_off";
    case kReasonLeak:
      return "leak";
    case kReasonLeakSilent:
      return "leak_sensor_silent";
    case kReasonImuSilent:
      return "imu_silent";
    case kReasonDepthSilent:
      return "depth_silent";
    case kReasonCameraSilent:
      return "camera_silent";
    case kReasonMissionTime:
      return "mission_time";
    case kReasonAbort:
      return "abort";
    case kReasonDepthLimit:
      return "depth_limit";
    case kReasonEscSilent:
      return "esc_silent";
    case kReasonDepthStuck:
      return "depth_stuck";
    case kReasonDeadlineMisses:
      return "deadline_misses";
    default:
      return "?";
  }
}

Status validateFailsafe(const FailsafeConfig& c) {
  const std::pair<double, const char*> positive[] = {
      {c.imu_timeout_s, "imu_timeout_s"},       {c.depth_timeout_s, "depth_timeout_s"},
      {c.camera_timeout_s, "camera_timeout_s"}, {c.switch_timeout_s, "switch_timeout_s"},
      {c.max_depth_m, "max_depth_m"},
  };
  for (const auto& [v, name] : positive) {
    if (Status s = detail::requirePositive(v, std::string("failsafe.") + name); !s) return s;
  }
  const std::pair<double, const char*> non_negative[] = {
      {c.depth_hysteresis_m, "depth_hysteresis_m"},
      {c.mission_time_limit_s, "mission_time_limit_s"},
      {c.can_recovery_s, "can_recovery_s"},
      {c.esc_timeout_s, "esc_timeout_s"},
      {c.depth_stuck_s, "depth_stuck_s"},
  };
  for (const auto& [v, name] : non_negative) {
    if (Status s = detail::requireNonNegative(v, std::string("failsafe.") + name); !s) return s;
  }
  if (Status s = detail::requirePositive(c.depth_stuck_epsilon_m, "failsafe.depth_stuck_epsilon_m");
      !s) {
    return s;
  }
  if (!(c.depth_stuck_min_demand > 0.0 && c.depth_stuck_min_demand <= 1.0)) {
    return Error{
        "failsafe.depth_stuck_min_demand: must be in (0, 1] (a fraction of the heave "
        "limit), got " +
        detail::formatNumber(c.depth_stuck_min_demand)};
  }
  if (c.max_missed_deadlines < 0) {
    return Error{"failsafe.max_missed_deadlines: must be >= 0 (0: not watched), got " +
                 std::to_string(c.max_missed_deadlines)};
  }
  if (c.depth_hysteresis_m >= c.max_depth_m) {
    return Error{"failsafe.depth_hysteresis_m: must be < max_depth_m (" +
                 detail::formatNumber(c.max_depth_m) + "), got " +
                 detail::formatNumber(c.depth_hysteresis_m)};
  }
  return {};
}

void Failsafe::start(std::int64_t now_ns) {
  started_ = true;
  start_ns_ = now_ns;
}

bool Failsafe::silent(std::int64_t now_ns, std::int64_t t_ns, double timeout_s) const {
  const std::int64_t since = t_ns == kNeverNs ? start_ns_ : t_ns;
  return static_cast<double>(now_ns - since) > timeout_s * 1e9;
}

FailsafeStatus Failsafe::update(std::int64_t now_ns, const FailsafeInputs& in) {
  if (!started_) start(now_ns);
  const FailsafeConfig& c = config_;
  std::uint32_t active = kReasonNone;

  // Conditions that latch.
  if (in.kill_switch) latched_ |= kReasonKillSwitch;
  if (silent(now_ns, in.kill_switch_t_ns, c.switch_timeout_s)) latched_ |= kReasonKillSwitchSilent;
  if (in.leak) latched_ |= kReasonLeak;
  if (silent(now_ns, in.leak_t_ns, c.switch_timeout_s)) latched_ |= kReasonLeakSilent;
  if (c.mission_time_limit_s > 0.0 &&
      static_cast<double>(now_ns - start_ns_) > c.mission_time_limit_s * 1e9) {
    latched_ |= kReasonMissionTime;
  }
  std::uint32_t sensors = kReasonNone;
  if (silent(now_ns, in.imu_t_ns, c.imu_timeout_s)) sensors |= kReasonImuSilent;
  if (silent(now_ns, in.depth_t_ns, c.depth_timeout_s)) sensors |= kReasonDepthSilent;
  if (silent(now_ns, in.camera_t_ns, c.camera_timeout_s)) sensors |= kReasonCameraSilent;
  if (c.esc_timeout_s > 0.0 && silent(now_ns, in.esc_t_ns, c.esc_timeout_s)) {
    sensors |= kReasonEscSilent;
  }
  if (c.max_missed_deadlines > 0 && in.missed_deadlines >= c.max_missed_deadlines) {
    sensors |= kReasonDeadlineMisses;
  }
  if (c.latch_sensor_silence) latched_ |= sensors;
  // Stuck: judged on a reading that is still arriving (a silent one is the case above).
  const bool has_depth = in.depth_t_ns != kNeverNs && (sensors & kReasonDepthSilent) == 0;
  if (depth_stuck_.update(now_ns, has_depth, in.depth_m, in.heave_demand_fraction)) {
    latched_ |= kReasonDepthStuck;
  }
  active |= latched_ | sensors;

  // CAN bus-off: clears once the bus has been back for can_recovery_s.
  if (in.can_bus_off) {
    bus_was_off_ = true;
    bus_back_ns_ = kNeverNs;
  } else if (bus_was_off_) {
    if (bus_back_ns_ == kNeverNs) bus_back_ns_ = now_ns;
    if (static_cast<double>(now_ns - bus_back_ns_) >= c.can_recovery_s * 1e9) bus_was_off_ = false;
  }
  if (bus_was_off_) active |= kReasonCanBusOff;

  // Depth limit with hysteresis. Only a fresh depth counts (a silent sensor is handled above).
  if (!(active & kReasonDepthSilent) && std::isfinite(in.depth_m)) {
    if (in.depth_m > c.max_depth_m) {
      depth_limited_ = true;
    } else if (in.depth_m < c.max_depth_m - c.depth_hysteresis_m) {
      depth_limited_ = false;
    }
  }
  if (depth_limited_) active |= kReasonDepthLimit;

  FailsafeStatus s;
  s.active = active;
  s.latched = latched_;
  auto decide = [&s, active](std::uint32_t mask, FailsafeAction a) {
    if (s.action != FailsafeAction::kNone || (active & mask) == 0) return;
    s.action = a;
    // The cause: the lowest set bit of the mask that is active.
    const std::uint32_t hit = active & mask;
    s.cause = hit & (~hit + 1U);
  };
  decide(kReasonKillSwitch | kReasonKillSwitchSilent, FailsafeAction::kKill);
  decide(kReasonCanBusOff, FailsafeAction::kSafeStop);
  decide(kReasonLeak | kReasonLeakSilent, FailsafeAction::kSafeSurface);
  decide(kReasonAbort, safe(c.abort_action));
  decide(kReasonImuSilent | kReasonDepthSilent | kReasonCameraSilent | kReasonEscSilent |
             kReasonDepthStuck | kReasonDeadlineMisses,
         safe(c.sensor_silent_action));
  decide(kReasonMissionTime, safe(c.mission_time_action));
  decide(kReasonDepthLimit, FailsafeAction::kAscend);
  status_ = s;
  return s;
}

}  // namespace ssl::control
