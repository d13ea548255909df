// TunableParam: the controller's parameters that may change while it runs (DroneCAN
// param.GetSet), with what may change them when, and how far.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "control/controller_config.hpp"

namespace ssl::control {

// The list is short on purpose: gains and thresholds whose change takes effect at the next
// step without re-planning anything (no allocation, no state reset). A parameter that shapes a
// mission (the search pattern, stand-off vs dock, the depth band) or a safety margin (the
// failsafe) changes only in the configuration file and a restart.
enum class TunableParam : std::uint8_t {
  kYawKp,
  kYawKi,
  kYawKd,
  kDepthKp,
  kDepthKi,
  kDepthKd,
  kSurgeKp,
  kSurgeKi,
  kSurgeKd,
  kSwayKp,
  kSwayKi,
  kSwayKd,
  kStandoff,
  kAlignTolerance,
  kMaxBearingForSurge,
  kMinConfidence,
  kLostTimeout,
  kCollisionThreshold,
  kPressSurge,
  kCount
};
inline constexpr std::size_t kTunableCount = static_cast<std::size_t>(TunableParam::kCount);

struct TunableSpec {
  std::string_view name;  // as the configuration file spells it, under `controller.`
  bool integer = false;   // an integer field (param.Value integer_value), else real
  // May change while the thrusters are armed. The others are refused then (a contact
  // threshold changed mid-dock could call contact where there is none).
  bool safe_live = false;
  // The range a change may take, from the configured value c: [lo_abs, hi_abs], its top
  // lowered to c x factor when factor > 0 (a gain is tuned up to a factor of its file's
  // value; a larger one is a new configuration, reviewed as such; 1 when c is 0).
  double lo_abs = 0.0;
  double hi_abs = 0.0;
  double factor = 0.0;
};

const TunableSpec& tunableSpec(TunableParam p);
std::optional<TunableParam> findTunable(std::string_view name);

// Whether `config` has the parameter at all: the stand-off only on a stand-off mission
// (home.standoff_m > 0: switching to or from docking is a mission change).
bool tunableApplies(const ControllerConfig& config, TunableParam p);

double tunableValue(const ControllerConfig& config, TunableParam p);
// Sets the field (integers rounded). No allocation, no check: see tunableRange.
void setTunable(ControllerConfig& config, TunableParam p, double value);

struct TunableRange {
  double min = 0.0;
  double max = 0.0;
};
// The range around `configured` (the file's value) that a change may take.
TunableRange tunableRange(TunableParam p, double configured);

}  // namespace ssl::control
