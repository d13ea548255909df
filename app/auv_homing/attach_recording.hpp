// --record: the recorder and its taps between the service and the HAL's camera and CAN bus.
#pragma once

#include <memory>
#include <optional>

#include "base/result.hpp"
#include "command_line.hpp"
#include "hal_bundle.hpp"
#include "recording/recorder.hpp"
#include "recording/recording_taps.hpp"
#include "startup.hpp"

namespace ssl::auv_homing {

struct RecordingTaps {
  std::unique_ptr<recording::Recorder> recorder;
  std::optional<recording::RecordingCamera> camera;
  std::optional<recording::RecordingCanBus> can;
};

// Opens a recorder in options.record_dir (its header: the camera's format, the clock's time,
// the lock-step tick, the configuration and simulator files) and puts its taps between the
// service and the HAL: bundle.io's camera and CAN bus become the taps. The taps must outlive
// the service, which sends a last zero through them when it is destroyed. The error's
// message is what auv-homing prints after "auv-homing: ".
Result<std::unique_ptr<RecordingTaps>> attachRecording(const Options& options,
                                                       const Startup& startup, HalBundle& bundle);

}  // namespace ssl::auv_homing
