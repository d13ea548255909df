// ControllerConfig: default gains and validate(), which names the field that is wrong.
#include "control/controller_config.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "control/field_checks.hpp"

namespace ssl::control {
namespace {

Status inRange(double v, double lo, double hi, const std::string& field,
               const std::string& range_text) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    return Error{field + ": must be within " + range_text + ", got " + detail::formatNumber(v)};
  }
  return {};
}

// Each check returns early with the first error.
#define SSL_CHECK(expr)            \
  do {                             \
    if (Status s_ = (expr); !s_) { \
      return s_;                   \
    }                              \
  } while (false)

}  // namespace

PidConfig defaultYawPid() {
  PidConfig c;
  c.kp = 8.0;  // N m per rad
  c.ki = 0.8;  // N m per rad s
  c.kd = 6.0;  // N m per rad/s (from the gyro)
  c.output_min = -10.0;
  c.output_max = 10.0;
  c.rate_limit_per_s = 40.0;
  c.derivative_filter_s = 0.1;
  c.integral_zone = 0.35;  // rad
  c.wrap_angle = true;
  return c;
}

PidConfig defaultDepthPid() {
  PidConfig c;
  c.kp = 40.0;  // N per m
  c.ki = 4.0;
  c.kd = 40.0;  // N per m/s
  c.output_min = -40.0;
  c.output_max = 40.0;
  c.rate_limit_per_s = 100.0;
  c.derivative_filter_s = 0.15;
  c.integral_zone = 0.3;  // m
  return c;
}

PidConfig defaultSurgePid() {
  PidConfig c;
  c.kp = 20.0;  // N per m of range error
  c.ki = 1.0;
  c.kd = 30.0;  // N per m/s of range rate
  c.output_min = -30.0;
  c.output_max = 30.0;
  c.rate_limit_per_s = 60.0;
  c.derivative_filter_s = 0.2;
  c.integral_limit = 10.0;
  c.integral_zone = 0.3;  // m
  return c;
}

PidConfig defaultSwayPid() {
  PidConfig c;
  c.kp = 10.0;  // N per m of lateral offset
  c.kd = 20.0;
  c.output_min = -15.0;
  c.output_max = 15.0;
  c.rate_limit_per_s = 40.0;
  c.derivative_filter_s = 0.2;
  return c;
}

Status ControllerConfig::validate() const {
  constexpr double kPi = std::numbers::pi;
  SSL_CHECK(detail::requirePositive(period_s, "period_s"));
  if (!std::isfinite(max_dt_s) || max_dt_s < period_s) {
    return Error{"max_dt_s: must be >= period_s (" + detail::formatNumber(period_s) + "), got " +
                 detail::formatNumber(max_dt_s)};
  }
  SSL_CHECK(inRange(target.min_confidence, 0.0, 1.0, "target.min_confidence", "0..1"));
  SSL_CHECK(detail::requirePositive(target.max_age_s, "target.max_age_s"));

  SSL_CHECK(detail::requirePositive(depth.max_depth_m, "depth.max_depth_m"));
  if (!std::isfinite(depth.min_depth_m) || depth.min_depth_m < 0.0 ||
      depth.min_depth_m >= depth.max_depth_m) {
    return Error{"depth.min_depth_m: must be >= 0 and < depth.max_depth_m (" +
                 detail::formatNumber(depth.max_depth_m) + "), got " +
                 detail::formatNumber(depth.min_depth_m)};
  }
  if (depth.max_depth_m > failsafe.max_depth_m) {
    return Error{"depth.max_depth_m: must be <= failsafe.max_depth_m (" +
                 detail::formatNumber(failsafe.max_depth_m) + "), got " +
                 detail::formatNumber(depth.max_depth_m)};
  }
  SSL_CHECK(detail::requirePositive(depth.ascend_heave_n, "depth.ascend_heave_n"));

  if (!std::isfinite(search.yaw_rate_rad_s) || search.yaw_rate_rad_s == 0.0) {
    return Error{"search.yaw_rate_rad_s: must be finite and not 0, got " +
                 detail::formatNumber(search.yaw_rate_rad_s)};
  }
  SSL_CHECK(detail::requirePositive(search.max_yaw_lead_rad, "search.max_yaw_lead_rad"));
  if (search.depths_m.empty()) return Error{"search.depths_m: must list at least one depth"};
  const std::string depth_range = detail::formatNumber(depth.min_depth_m) + ".." +
                                  detail::formatNumber(depth.max_depth_m) +
                                  " (depth.min_depth_m..depth.max_depth_m)";
  for (std::size_t i = 0; i < search.depths_m.size(); ++i) {
    SSL_CHECK(inRange(search.depths_m[i], depth.min_depth_m, depth.max_depth_m,
                      "search.depths_m[" + std::to_string(i) + "]", depth_range));
  }
  SSL_CHECK(detail::requirePositive(search.step_period_s, "search.step_period_s"));
  if (search.spins_per_stop < 1) {
    return Error{"search.spins_per_stop: must be >= 1, got " +
                 std::to_string(search.spins_per_stop)};
  }
  if (search.max_legs < 0) {
    return Error{"search.max_legs: must be >= 0, got " + std::to_string(search.max_legs)};
  }
  SSL_CHECK(detail::requirePositive(search.leg_s, "search.leg_s"));
  SSL_CHECK(detail::requireNonNegative(search.transit_surge_n, "search.transit_surge_n"));
  SSL_CHECK(detail::requireNonNegative(search.give_up_s, "search.give_up_s"));

  if (!std::isfinite(align.tolerance_rad) || align.tolerance_rad <= 0.0 ||
      align.tolerance_rad >= kPi) {
    return Error{"align.tolerance_rad: must be in (0, pi), got " +
                 detail::formatNumber(align.tolerance_rad)};
  }
  SSL_CHECK(detail::requireNonNegative(align.dwell_s, "align.dwell_s"));

  SSL_CHECK(detail::requireNonNegative(home.standoff_m, "home.standoff_m"));
  if (!std::isfinite(home.max_bearing_for_surge_rad) || home.max_bearing_for_surge_rad <= 0.0 ||
      home.max_bearing_for_surge_rad > kPi / 2) {
    return Error{"home.max_bearing_for_surge_rad: must be in (0, pi/2], got " +
                 detail::formatNumber(home.max_bearing_for_surge_rad)};
  }
  if (!std::isfinite(home.depth_offset_m)) {
    return Error{"home.depth_offset_m: must be finite, got " +
                 detail::formatNumber(home.depth_offset_m)};
  }
  SSL_CHECK(detail::requireNonNegative(home.dock_min_surge_n, "home.dock_min_surge_n"));
  SSL_CHECK(detail::requireNonNegative(home.dock_blind_range_m, "home.dock_blind_range_m"));
  SSL_CHECK(detail::requireNonNegative(home.dock_blind_timeout_s, "home.dock_blind_timeout_s"));
  SSL_CHECK(detail::requireNonNegative(home.dock_final_range_m, "home.dock_final_range_m"));
  SSL_CHECK(detail::requireNonNegative(home.dock_contact_speed_m_s, "home.dock_contact_speed_m_s"));
  SSL_CHECK(detail::requirePositive(home.dock_speed_gain_n_per_m, "home.dock_speed_gain_n_per_m"));
  SSL_CHECK(
      detail::requireNonNegative(home.dock_current_gain_n_per_m, "home.dock_current_gain_n_per_m"));
  SSL_CHECK(inRange(home.axis_sigma_rad, 0.0, kPi / 2, "home.axis_sigma_rad", "0..pi/2"));
  SSL_CHECK(detail::requireNonNegative(home.axis_ki_n_per_m_s, "home.axis_ki_n_per_m_s"));

  if (docked.collision_threshold_adc < 0) {
    return Error{"docked.collision_threshold_adc: must be >= 0, got " +
                 std::to_string(docked.collision_threshold_adc)};
  }
  SSL_CHECK(detail::requirePositive(docked.press_surge_n, "docked.press_surge_n"));
  SSL_CHECK(detail::requirePositive(docked.contact_loss_s, "docked.contact_loss_s"));
  SSL_CHECK(detail::requirePositive(docked.backoff_surge_n, "docked.backoff_surge_n"));
  SSL_CHECK(detail::requireNonNegative(docked.backoff_s, "docked.backoff_s"));
  SSL_CHECK(detail::requirePositive(lost.timeout_s, "lost.timeout_s"));
  SSL_CHECK(detail::requireNonNegative(lost.return_range_m, "lost.return_range_m"));
  SSL_CHECK(detail::requireNonNegative(lost.return_speed_m_s, "lost.return_speed_m_s"));
  SSL_CHECK(detail::requireNonNegative(lost.return_gain_per_s, "lost.return_gain_per_s"));
  SSL_CHECK(detail::requirePositive(lost.max_position_sigma_m, "lost.max_position_sigma_m"));
  SSL_CHECK(detail::requireNonNegative(search.hold_gain_per_s, "search.hold_gain_per_s"));
  SSL_CHECK(detail::requireNonNegative(search.hold_speed_m_s, "search.hold_speed_m_s"));
  SSL_CHECK(current.validate("current"));
  SSL_CHECK(detail::requireNonNegative(target.lost_grace_s, "target.lost_grace_s"));
  SSL_CHECK(detail::requirePositive(safe.surface_heave_n, "safe.surface_heave_n"));

  SSL_CHECK(validatePid(yaw_pid, "yaw_pid"));
  SSL_CHECK(validatePid(depth_pid, "depth_pid"));
  SSL_CHECK(validatePid(surge_pid, "surge_pid"));
  SSL_CHECK(validatePid(sway_pid, "sway_pid"));
  if (!yaw_pid.wrap_angle) return Error{"yaw_pid.wrap_angle: must be true (yaw is an angle)"};
  if (depth_pid.wrap_angle) return Error{"depth_pid.wrap_angle: must be false"};
  if (surge_pid.wrap_angle) return Error{"surge_pid.wrap_angle: must be false"};
  if (sway_pid.wrap_angle) return Error{"sway_pid.wrap_angle: must be false"};

  SSL_CHECK(validateFailsafe(failsafe));

  const Result<ThrusterAllocator> alloc = ThrusterAllocator::create(allocation);
  if (!alloc.ok()) return alloc.error();
  for (const int axis : {kSurge, kHeave, kYaw}) {
    if (!alloc->controllable(axis)) {
      return Error{std::string("allocation.matrix: the thrusters cannot command ") +
                   axisName(axis) + " on its own (homing needs surge, heave and yaw)"};
    }
  }
  const bool sway_used = sway_pid.kp != 0.0 || sway_pid.ki != 0.0 || sway_pid.kd != 0.0;
  if (sway_used && !alloc->controllable(kSway)) {
    return Error{"sway_pid: gains are set but the thrusters cannot command sway (set them to 0)"};
  }
  return {};
}

#undef SSL_CHECK

}  // namespace ssl::control
