// Running the HomingService: its threads in real time, or every step in one thread (lock-step).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "hal/clock.hpp"
#include "homing_service.hpp"
#include "rt/loop_timer.hpp"

namespace ssl::auv_homing {

// The service's threads, as a starvation hook names them.
enum class ServiceThread : std::uint8_t { kVision, kTracker, kControl, kCan };

struct RunOptions {
  double control_rate_hz = 20.0;
  std::int64_t duration_ns = 0;  // 0: until stop is set
  // Called with each controller record: in the telemetry thread (runThreads), in the caller's
  // (runLockstep), and in the caller's for the last records after the threads have stopped.
  std::function<void(const ControlRecord&)> on_record;
  // Called once in each service thread as it starts, with its name ("vision", "tracker",
  // "control", "can", "vision_helper", "telemetry"): where the real-time policy (priority,
  // affinity) is applied.
  std::function<void(const char* thread)> on_thread_start;
  // Lock-step only: CPU starvation, deterministic. Asked before each step of each tick; true
  // skips that thread's step for the tick, as a thread that gets no CPU while simulated time
  // passes (the world, the camera and the ESCs carry on). Unset: every thread runs.
  std::function<bool(ServiceThread thread, std::int64_t now_ns)> starved;
};

struct RunSummary {
  std::uint64_t control_deadline_misses = 0;  // control cycles started a period or more late
  std::uint64_t control_cycles = 0;
  std::int64_t ran_ns = 0;
};

// Real time: the vision, tracker, control and CAN threads, each running its step function
// (see HomingService), and a telemetry thread that drains the controller records into
// on_record; the calling thread waits for the stop or the duration. The
// control thread steps at the fixed rate and also as soon as a new estimate is published, so
// a frame's command does not wait for the next tick. Returns when `stop` is set or the
// duration has passed; the threads stop in order (vision, tracker, control) and the CAN
// thread sends zero to the thrusters as its last act, whatever ended the run.
RunSummary runThreads(HomingService& service, const hal::Clock& clock, const RunOptions& options,
                      const std::atomic<bool>& stop);

// Lock-step: one thread, deterministic. `advance(dt_ns)` moves the world (the simulator) and
// `clock` reads its time. Each tick: advance, CAN in, vision (every frame the world made),
// tracker, control (on its period or a new estimate), CAN out; a step options.starved()
// names is skipped. Ends with thrusters at zero.
RunSummary runLockstep(HomingService& service, const hal::Clock& clock,
                       const std::function<void(std::int64_t dt_ns)>& advance,
                       const RunOptions& options, const std::atomic<bool>& stop,
                       std::int64_t tick_ns = 2'000'000);

}  // namespace ssl::auv_homing
