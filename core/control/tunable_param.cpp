// The tunable parameters' table and their fields in ControllerConfig.
#include "control/tunable_param.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ssl::control {
namespace {

// Gains: from 0 (the term off) to 4 times the file's value. Thresholds: their own bounds.
constexpr double kGainFactor = 4.0;
constexpr std::array<TunableSpec, kTunableCount> kSpecs{{
    {"yaw_pid.kp", false, true, 0.0, 1e4, kGainFactor},
    {"yaw_pid.ki", false, true, 0.0, 1e4, kGainFactor},
    {"yaw_pid.kd", false, true, 0.0, 1e4, kGainFactor},
    {"depth_pid.kp", false, true, 0.0, 1e4, kGainFactor},
    {"depth_pid.ki", false, true, 0.0, 1e4, kGainFactor},
    {"depth_pid.kd", false, true, 0.0, 1e4, kGainFactor},
    {"surge_pid.kp", false, true, 0.0, 1e4, kGainFactor},
    {"surge_pid.ki", false, true, 0.0, 1e4, kGainFactor},
    {"surge_pid.kd", false, true, 0.0, 1e4, kGainFactor},
    {"sway_pid.kp", false, true, 0.0, 1e4, kGainFactor},
    {"sway_pid.ki", false, true, 0.0, 1e4, kGainFactor},
    {"sway_pid.kd", false, true, 0.0, 1e4, kGainFactor},
    {"home.standoff_m", false, true, 0.5, 20.0, 0.0},
    {"align.tolerance_rad", false, true, 0.01, 0.5, 0.0},
    {"home.max_bearing_for_surge_rad", false, true, 0.05, 1.5, 0.0},
    {"target.min_confidence", false, true, 0.05, 0.99, 0.0},
    {"lost.timeout_s", false, true, 1.0, 600.0, 0.0},
    {"docked.collision_threshold_adc", true, false, 1.0, 4095.0, 0.0},
    {"docked.press_surge_n", false, false, 0.0, 50.0, 0.0},
}};

// The field each parameter names. A switch rather than a table of member pointers: the PID
// gains are two levels deep.
template <typename Config>
auto field(Config& c, TunableParam p) -> decltype(&c.home.standoff_m) {
  switch (p) {
    case TunableParam::kYawKp:
      return &c.yaw_pid.kp;
    case TunableParam::kYawKi:
      return &c.yaw_pid.ki;
    case TunableParam::kYawKd:
      return &c.yaw_pid.kd;
    case TunableParam::kDepthKp:
      return &c.depth_pid.kp;
    case TunableParam::kDepthKi:
      return &c.depth_pid.ki;
    case TunableParam::kDepthKd:
      return &c.depth_pid.kd;
    case TunableParam::kSurgeKp:
      return &c.surge_pid.kp;
    case TunableParam::kSurgeKi:
      return &c.surge_pid.ki;
    case TunableParam::kSurgeKd:
      return &c.surge_pid.kd;
    case TunableParam::kSwayKp:
      return &c.sway_pid.kp;
    case TunableParam::kSwayKi:
      return &c.sway_pid.ki;
    case TunableParam::kSwayKd:
      return &c.sway_pid.kd;
    case TunableParam::kStandoff:
      return &c.home.standoff_m;
    case TunableParam::kAlignTolerance:
      return &c.align.tolerance_rad;
    case TunableParam::kMaxBearingForSurge:
      return &c.home.max_bearing_for_surge_rad;
    case TunableParam::kMinConfidence:
      return &c.target.min_confidence;
    case TunableParam::kLostTimeout:
      return &c.lost.timeout_s;
    case TunableParam::kPressSurge:
      return &c.docked.press_surge_n;
    case TunableParam::kCollisionThreshold:
    case TunableParam::kCount:
      break;
  }
  return nullptr;
}

}  // namespace

const TunableSpec& tunableSpec(TunableParam p) { return kSpecs[static_cast<std::size_t>(p)]; }

std::optional<TunableParam> findTunable(std::string_view name) {
  for (std::size_t i = 0; i < kTunableCount; ++i) {
    if (kSpecs[i].name == name) return static_cast<TunableParam>(i);
  }
  return std::nullopt;
}

bool tunableApplies(const ControllerConfig& config, TunableParam p) {
  if (p == TunableParam::kStandoff) return config.home.standoff_m > 0.0;
  return p != TunableParam::kCount;
}

double tunableValue(const ControllerConfig& config, TunableParam p) {
  if (p == TunableParam::kCollisionThreshold) return config.docked.collision_threshold_adc;
  const double* f = field(config, p);
  return f != nullptr ? *f : 0.0;
}

void setTunable(ControllerConfig& config, TunableParam p, double value) {
  if (p == TunableParam::kCollisionThreshold) {
    config.docked.collision_threshold_adc = static_cast<int>(std::lround(value));
    return;
  }
  if (double* f = field(config, p)) *f = value;
}

TunableRange tunableRange(TunableParam p, double configured) {
  const TunableSpec& s = tunableSpec(p);
  TunableRange r{s.lo_abs, s.hi_abs};
  if (s.factor > 0.0) {
    // A gain of 0 (the term unused) may be brought in up to 1 (output units per error unit).
    const double hi = configured > 0.0 ? configured * s.factor : 1.0;
    r.max = std::min(r.max, hi);
  }
  return r;
}

}  // namespace ssl::control
