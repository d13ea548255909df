// What auv-homing prints on stdout: the configuration check, the start, the state changes, the
// exit summary.
#pragma once

#include <cstdint>

#include "command_line.hpp"
#include "control/homing_controller.hpp"
#include "hal_bundle.hpp"
#include "homing_service.hpp"
#include "recording/recorder.hpp"
#include "recording/replay_hal.hpp"
#include "service_messages.hpp"
#include "service_runner.hpp"
#include "startup.hpp"
#include "telemetry.hpp"

namespace ssl::auv_homing {

// --check-config: "auv-homing: FILE: OK (hal: sim, camera 640x480, ...)".
void printConfigCheck(const Startup& startup);

// The lines before the run: the configuration and the HAL (or the recording replayed, for
// `duration_ns`), the world, the recording's folder.
void printStart(const Options& options, const Startup& startup, const HalBundle& bundle,
                std::int64_t duration_ns, const recording::Recorder* recorder);

// "[   16.50 s] SEARCH -> ALIGN  (target at 9.11 m, bearing 25.8 deg)" when the record's state
// differs from `last` (which it then updates); t0_ns is the run's start.
void printStateChange(const auv_homing::ControlRecord& record, control::HomingState& last,
                      std::int64_t t0_ns);

// The exit summary: frames, latency, processing times, deadline misses, thrusters.
void printSummary(const auv_homing::HomingService& service, const auv_homing::RunSummary& run);
// The telemetry log's rows and how to plot them.
void printTelemetrySummary(const auv_homing::TelemetryWriter& telemetry);
// --record: what the recorder wrote and dropped.
void printRecorderSummary(const recording::Recorder& recorder);
// --replay: what the recording delivered, and (lock-step) how the service's sends compare
// with the recorded ones.
void printReplaySummary(const recording::ReplayHal& replay, bool lockstep);

}  // namespace ssl::auv_homing
