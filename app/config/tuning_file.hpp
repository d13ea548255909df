// The tuning file: the live-tuned parameters saved by DroneCAN param.ExecuteOpcode (SAVE),
// loaded over the configuration at start-up.
#pragma once

#include <array>
#include <string>

#include "base/result.hpp"
#include "control/controller_config.hpp"
#include "control/tunable_param.hpp"

namespace ssl::config {

// One value per control::TunableParam; `present[i]` false for a parameter this mission does
// not have (tunableApplies).
struct TuningValues {
  std::array<double, control::kTunableCount> value{};
  std::array<bool, control::kTunableCount> present{};
};

// The file's text: a YAML map of "controller.<name>: value", one line each, in the table's
// order, with a header that says where it came from.
std::string formatTuningFile(const TuningValues& values);

// Reads the tuning file at `path` against `configured` (the configuration file's controller
// section, which gives each parameter's range: control::tunableRange, so that saving and
// restarting cannot ratchet a gain beyond what the configuration allows). A missing file is
// no tuning (nothing present). Every error names the file and line, as the configuration's do
// ("params.yaml:3: controller.yaw_pid.kp: must be within 0..10 ..., got 12"). The file is
// written by the service itself (not a trusted input like the configuration): what it can
// hold is bounded by those ranges.
Result<TuningValues> readTuningFile(const std::string& path,
                                    const control::ControllerConfig& configured);
// The same on text (tests, the fuzzer); `name` is used in messages.
Result<TuningValues> readTuningText(const std::string& text, const std::string& name,
                                    const control::ControllerConfig& configured);
// Sets the values present over `config`.
void applyTuning(const TuningValues& tuning, control::ControllerConfig& config);

// Writes `text` to `path` atomically: a temporary file in the same directory, flushed to the
// disk, then renamed over it (a crash leaves the old file or the new one, never half of one).
Status writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace ssl::config
