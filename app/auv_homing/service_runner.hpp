// Running the HomingService: its threads in real time, or every step in one thread (lock-step).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>

#include "hal/clock.hpp"
#include "heartbeats.hpp"
#include "homing_service.hpp"
#include "liveness_monitor.hpp"
#include "rt/loop_timer.hpp"

namespace ssl::auv_homing {

// How long the vision thread waits for a frame in real time before it looks again (its
// heartbeat's longest quiet time while it is healthy).
inline constexpr std::int64_t kVisionAcquireTimeoutNs = 100'000'000;

struct RunOptions {
  double control_rate_hz = 20.0;
  // 0: until stop is set. Either way the run also ends when the service accepts a DroneCAN
  // RestartNode (HomingService::restartRequested).
  std::int64_t duration_ns = 0;
  // Called with each controller record: in the telemetry thread (runThreads), in the caller's
  // (runLockstep), and in the caller's for the last records after the threads have stopped.
  std::function<void(const ControlRecord&)> on_record;
  // Called once in each service thread as it starts, with its name ("vision", "tracker",
  // "control", "can", "vision_helper", "telemetry"): where the real-time policy (priority,
  // affinity) is applied.
  std::function<void(const char* thread)> on_thread_start;
  // CPU starvation, deterministic. Lock-step: asked before each step of each tick; true
  // skips that thread's step for the tick, as a thread that gets no CPU while simulated time
  // passes (the world, the camera and the ESCs carry on). Real time (a test hook: the
  // watchdog tests stall a thread with it): asked before each pass of each thread's loop;
  // true skips the step (and so its heartbeat) and sleeps 1 ms. Unset: every thread runs.
  std::function<bool(ServiceThread thread, std::int64_t now_ns)> starved;
  // The CAN thread's fixed rate (real time): it steps on this grid (the bus's keep-alive
  // slots, the thruster command schedule) and at once on a new demand.
  std::int64_t can_period_ns = 1'000'000;
  // systemd's notifications, called from the calling thread (real time: the liveness monitor,
  // which samples the heartbeats every 10 ms; lock-step: the loop).
  // on_ready: once, when every thread (vision, tracker, control, CAN) has run its step once
  // (lock-step: after the first tick). on_keepalive: at most every keepalive_period_ns
  // (wall time), and in real time only while every thread is live by `liveness` (see
  // LivenessMonitor): a stalled thread withholds it until it advances again.
  std::function<void()> on_ready;
  std::function<void()> on_keepalive;
  std::int64_t keepalive_period_ns = 500'000'000;
  LivenessBudgets liveness;
};

struct RunSummary {
  std::uint64_t control_deadline_misses = 0;  // control cycles started a period or more late
  std::uint64_t control_cycles = 0;
  std::int64_t ran_ns = 0;
  // Real time, the liveness monitor: keep-alives sent, and per thread (ServiceThread's order)
  // how many times it went from live to stalled after READY.
  std::uint64_t keepalives = 0;
  std::array<std::uint64_t, kServiceThreads> stalls{};
};

// Real time: the vision, tracker, control and CAN threads, each running its step function
// (see HomingService), and a telemetry thread that drains the controller records into
// on_record; the calling thread monitors the threads' heartbeats (on_ready, on_keepalive)
// until the stop or the duration. The control thread steps at the fixed rate and also as
// soon as a new estimate is published, so a frame's command does not wait for the next tick;
// the CAN thread at can_period_ns and on each new demand. Both sleep on absolute deadlines
// (no drift); their deadline statistics go to the service's stats (recordLoopStats). Returns when
// `stop` is set or the duration has passed; the threads stop in order (vision, tracker, control)
// and the CAN thread sends zero to the thrusters as its last act, whatever ended the run.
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
