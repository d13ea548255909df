// runMode: the service run on its HAL, in lock-step or in real time, until stopped.
#pragma once

#include <atomic>

#include "hal_bundle.hpp"
#include "homing_service.hpp"
#include "recording/recorder.hpp"
#include "service_runner.hpp"

namespace ssl::auv_homing {

// Runs `homing` on `bundle` until `stop` is set or options.duration_ns has passed, in one of
// four modes:
//   lock-step (the simulator with --lockstep, a replay --as-fast-as-possible): one thread
//     steps the HAL (the world or the recording), the service and the recorder in turn, at
//     bundle.lockstep_tick_ns; deterministic;
//   a replay at the recorded pace: the service's threads, and a feeder thread that hands the
//     recording's frames and CAN lines over as the paced clock reaches them;
//   the simulator in real time: the service's threads, and the world's own thread, paced to
//     the wall clock;
//   the vehicle: the service's threads (the drivers deliver by themselves).
// `recorder` (--record; else null) writes between the ticks in lock-step (nothing is
// dropped), in its own thread otherwise.
auv_homing::RunSummary runMode(auv_homing::HomingService& homing, HalBundle& bundle, bool lockstep,
                               const auv_homing::RunOptions& options, const std::atomic<bool>& stop,
                               recording::Recorder* recorder);

}  // namespace ssl::auv_homing
