// The service's threads (real time) and the single-threaded lock-step loop.
#include "service_runner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>

#include "rt/loop_timer.hpp"

namespace ssl::auv_homing {
namespace {

constexpr std::int64_t kIdleSleepNs = 1'000'000;  // idle threads look again after 1 ms

void sleepNs(std::int64_t ns) { std::this_thread::sleep_for(std::chrono::nanoseconds(ns)); }

void drainRecords(HomingService& service, const RunOptions& options) {
  ControlRecord r;
  while (service.popRecord(r)) {
    if (options.on_record) options.on_record(r);
  }
}

// The control schedule shared by both runners: rt::LoopTimer's fixed grid, plus an immediate
// step when a new estimate is waiting. Missed periods are skipped, not caught up (a burst of
// control steps after a stall would only repeat the same command), and counted: a cycle
// that starts a period or more late is one deadline miss.
class ControlSchedule {
 public:
  ControlSchedule(double rate_hz, std::int64_t start_ns)
      : timer_(makeTimer(static_cast<std::int64_t>(1e9 / rate_hz))) {
    timer_.start(start_ns);
  }

  // True when the controller should step now: a grid cycle is due (it begins here) or an
  // estimate is pending.
  bool due(std::int64_t now_ns, bool estimate_pending, RunSummary& summary) {
    if (now_ns >= timer_.nextWakeNs()) {
      const rt::CycleTiming c = timer_.beginCycle(now_ns);
      ++summary.control_cycles;
      if (c.skipped > 0) ++summary.control_deadline_misses;
      return true;
    }
    return estimate_pending;
  }
  // The step that due() allowed has ended (the grid's execution and overrun statistics; a
  // step on a pending estimate alone began no cycle, and LoopTimer ignores its end).
  void stepped(std::int64_t now_ns) { (void)timer_.endCycle(now_ns); }
  // Time until the next period starts (<= 0: due).
  [[nodiscard]] std::int64_t untilDueNs(std::int64_t now_ns) const {
    return timer_.nextWakeNs() - now_ns;
  }

 private:
  // The rate is checked when the configuration loads (> 0): a period of at least 1 ns keeps
  // the timer valid whatever it is given.
  static rt::LoopTimer makeTimer(std::int64_t period_ns) {
    return *rt::LoopTimer::create(std::max<std::int64_t>(period_ns, 1));
  }

  rt::LoopTimer timer_;
};

}  // namespace

RunSummary runThreads(HomingService& service, const hal::Clock& clock, const RunOptions& options,
                      const std::atomic<bool>& stop) {
  RunSummary summary;
  const std::int64_t t0 = clock.nowNs();
  std::atomic<bool> stop_pipeline{false};
  std::atomic<bool> stop_can{false};
  auto started = [&](const char* name) {
    if (options.on_thread_start) options.on_thread_start(name);
  };
  std::thread vision([&] {
    started("vision");
    while (!stop_pipeline.load(std::memory_order_relaxed)) {
      // No frame: a timeout (already waited) or a camera error, which returns at once (a
      // camera unplugged and being reopened): the pause keeps that from spinning a core.
      if (!service.visionStep(100'000'000, clock.nowNs())) sleepNs(kIdleSleepNs);
    }
  });
  // The vision thread's helpers: a full frame's coarse response is split with them
  // (HelperPool); they sleep between full frames.
  std::array<std::thread, HelperPool::kMaxHelpers> helpers;
  const int num_helpers = service.helperThreads();  // in [0, kMaxHelpers]: create() checked
  for (int i = 0; i < num_helpers; ++i) {
    helpers[static_cast<std::size_t>(i)] = std::thread([&] {
      started("vision_helper");
      service.helperPool().serve(stop_pipeline);
    });
  }
  std::thread tracker([&] {
    started("tracker");
    Wakeup& wake = service.trackerWakeup();
    while (!stop_pipeline.load(std::memory_order_relaxed)) {
      const std::uint32_t seen = wake.value();
      if (!service.trackerStep()) wake.waitFor(seen, kIdleSleepNs);
    }
  });
  RunSummary control_summary;
  std::thread control([&] {
    started("control");
    ControlSchedule schedule(options.control_rate_hz, clock.nowNs());
    Wakeup& wake = service.controlWakeup();
    while (!stop_pipeline.load(std::memory_order_relaxed)) {
      const std::uint32_t seen = wake.value();
      const std::int64_t now = clock.nowNs();
      if (schedule.due(now, service.estimatePending(), control_summary)) {
        service.controlStep(now, control_summary.control_deadline_misses);
        schedule.stepped(clock.nowNs());
      } else {
        // Until a new estimate or the next period, whichever comes first (at most 1 ms, so
        // that a stop request is seen).
        wake.waitFor(seen, std::clamp<std::int64_t>(schedule.untilDueNs(now), 1, kIdleSleepNs));
      }
    }
  });
  std::thread can([&] {
    started("can");
    Wakeup& wake = service.canWakeup();
    while (!stop_can.load(std::memory_order_relaxed)) {
      const std::uint32_t seen = wake.value();
      service.canStep(clock.nowNs());
      // Every 1 ms (the bus, the keep-alive slots), and at once on a new demand.
      wake.waitFor(seen, kIdleSleepNs);
    }
    // Every way out of the run ends here: zero to the thrusters, disarmed.
    service.stopThrusters(clock.nowNs());
  });
  // The records (telemetry file, state changes, the watchdog ping) are drained by a thread of
  // their own, so that file I/O runs under threads.telemetry's policy, below the loop's.
  std::atomic<bool> stop_telemetry{false};
  std::thread telemetry([&] {
    started("telemetry");
    while (!stop_telemetry.load(std::memory_order_relaxed)) {
      drainRecords(service, options);
      sleepNs(20'000'000);
    }
  });
  while (!stop.load(std::memory_order_relaxed) &&
         (options.duration_ns <= 0 || clock.nowNs() - t0 < options.duration_ns)) {
    sleepNs(10'000'000);
  }
  stop_pipeline.store(true);
  vision.join();
  for (int i = 0; i < num_helpers; ++i) helpers[static_cast<std::size_t>(i)].join();
  tracker.join();
  control.join();
  // One more CAN cycle sees the controller's last demand; then the CAN thread stops it.
  stop_can.store(true);
  can.join();
  stop_telemetry.store(true);
  telemetry.join();
  drainRecords(service, options);
  summary = control_summary;
  summary.ran_ns = clock.nowNs() - t0;
  return summary;
}

RunSummary runLockstep(HomingService& service, const hal::Clock& clock,
                       const std::function<void(std::int64_t dt_ns)>& advance,
                       const RunOptions& options, const std::atomic<bool>& stop,
                       std::int64_t tick_ns) {
  RunSummary summary;
  const std::int64_t t0 = clock.nowNs();
  ControlSchedule schedule(options.control_rate_hz, t0);
  while (!stop.load(std::memory_order_relaxed) &&
         (options.duration_ns <= 0 || clock.nowNs() - t0 < options.duration_ns)) {
    advance(tick_ns);
    const std::int64_t now = clock.nowNs();
    auto runs = [&](ServiceThread t) { return !options.starved || !options.starved(t, now); };
    const bool can = runs(ServiceThread::kCan);
    if (can) service.canStep(now);
    if (runs(ServiceThread::kVision)) {
      while (service.visionStep(0, now)) {
      }
    }
    if (runs(ServiceThread::kTracker)) (void)service.trackerStep();
    if (runs(ServiceThread::kControl) && schedule.due(now, service.estimatePending(), summary)) {
      service.controlStep(now, summary.control_deadline_misses);
      schedule.stepped(now);
    }
    if (can) service.canStep(now);
    drainRecords(service, options);
  }
  service.stopThrusters(clock.nowNs());
  drainRecords(service, options);
  summary.ran_ns = clock.nowNs() - t0;
  return summary;
}

}  // namespace ssl::auv_homing
