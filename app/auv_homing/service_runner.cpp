// The service's threads (real time) and the single-threaded lock-step loop.
#include "service_runner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>

#include "rt/loop_timer.hpp"

namespace ssl::auv_homing {
namespace {

constexpr std::int64_t kIdleSleepNs = 1'000'000;       // idle threads look again after 1 ms
constexpr std::int64_t kMonitorPeriodNs = 10'000'000;  // the liveness monitor's sampling

void sleepNs(std::int64_t ns) { std::this_thread::sleep_for(std::chrono::nanoseconds(ns)); }

void drainRecords(HomingService& service, const RunOptions& options) {
  ControlRecord r;
  while (service.popRecord(r)) {
    if (options.on_record) options.on_record(r);
  }
}

// The rates are checked when the configuration loads (> 0): a period of at least 1 ns keeps
// the timer valid whatever it is given.
rt::LoopTimer periodTimer(std::int64_t period_ns) {
  return *rt::LoopTimer::create(std::max<std::int64_t>(period_ns, 1));
}

// A deadline on the service's clock as a CLOCK_MONOTONIC one, for Wakeup::waitUntil. The
// threads keep time on a hal::Clock: hal::SteadyClock on the vehicle (CLOCK_MONOTONIC itself),
// a recording::PacedClock in a paced replay (the steady clock plus an offset). Converting at
// the point of waiting, deadline - clock now + CLOCK_MONOTONIC now, is exact for both (the
// offset cancels; only the ~50 ns between the two reads is error) and does not accumulate:
// each wait converts its own grid point, computed on the grid, so the period does not drift.
// Using waitUntil only when the clock is the steady one would need a type test on the clock
// and a relative poll for every other; the conversion serves every clock that runs at the
// wall's rate, which all the real-time ones do (the lock-step clocks never wait).
std::int64_t monotonicDeadline(const hal::Clock& clock, std::int64_t deadline_ns) {
  return monotonicNowNs() + (deadline_ns - clock.nowNs());
}

// The control schedule shared by both runners: rt::LoopTimer's fixed grid, plus an immediate
// step when a new estimate is waiting. Missed periods are skipped, not caught up (a burst of
// control steps after a stall would only repeat the same command), and counted: a cycle
// that starts a period or more late is one deadline miss.
class ControlSchedule {
 public:
  ControlSchedule(double rate_hz, std::int64_t start_ns)
      : timer_(periodTimer(static_cast<std::int64_t>(1e9 / rate_hz))) {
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
  // When the next period starts (the service clock's time).
  [[nodiscard]] std::int64_t nextWakeNs() const { return timer_.nextWakeNs(); }
  [[nodiscard]] const rt::DeadlineStats& stats() const { return timer_.stats(); }

 private:
  rt::LoopTimer timer_;
};

// The calling thread of runThreads: the heartbeats' monitor and systemd's notifications. Here
// rather than in the telemetry thread, whose file writes may block for as long as the disk
// likes: a watchdog fed from there would prove the disk, and starve on it. The main thread
// does nothing else while the service runs, and what it does here is cheap (six relaxed
// loads every 10 ms, a datagram every keepalive_period_ns).
class KeepAlive {
 public:
  explicit KeepAlive(const RunOptions& options) : options_(options), monitor_(options.liveness) {}

  void check(const HeartbeatSample& sample, std::int64_t now_ns, RunSummary& summary) {
    monitor_.observe(sample, now_ns);
    if (!ready_) {
      if (!monitor_.allRanOnce()) return;
      ready_ = true;
      if (options_.on_ready) options_.on_ready();
      next_ns_ = now_ns;
    }
    for (std::size_t i = 0; i < kServiceThreads; ++i) {
      const bool live = monitor_.live(static_cast<ServiceThread>(i));
      if (was_live_[i] && !live) ++summary.stalls[i];
      was_live_[i] = live;
    }
    if (now_ns >= next_ns_ && monitor_.allLive()) {
      if (options_.on_keepalive) options_.on_keepalive();
      ++summary.keepalives;
      next_ns_ = now_ns + options_.keepalive_period_ns;
    }
  }

 private:
  const RunOptions& options_;
  LivenessMonitor monitor_;
  bool ready_ = false;
  std::int64_t next_ns_ = 0;
  std::array<bool, kServiceThreads> was_live_{true, true, true, true};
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
  // The test hook (RunOptions::starved): unset in the program, so one branch per pass. A
  // starved thread skips its step (and its heartbeat) and looks again after a pause.
  auto starved = [&](ServiceThread t) {
    if (!options.starved || !options.starved(t, clock.nowNs())) return false;
    sleepNs(kIdleSleepNs);
    return true;
  };
  std::thread vision([&] {
    started("vision");
    while (!stop_pipeline.load(std::memory_order_relaxed)) {
      if (starved(ServiceThread::kVision)) continue;
      // No frame: a timeout (already waited) or a camera error, which returns at once (a
      // camera unplugged and being reopened): the pause keeps that from spinning a core.
      if (!service.visionStep(kVisionAcquireTimeoutNs, clock.nowNs())) sleepNs(kIdleSleepNs);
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
      if (starved(ServiceThread::kTracker)) continue;
      // On the handoff; the 1 ms is for the attitude samples, which the CAN thread pushes
      // without a notify (1 kHz, into a 256-sample ring).
      if (!service.trackerStep()) wake.waitFor(seen, kIdleSleepNs);
    }
  });
  RunSummary control_summary;
  rt::DeadlineStats control_loop;
  std::thread control([&] {
    started("control");
    ControlSchedule schedule(options.control_rate_hz, clock.nowNs());
    Wakeup& wake = service.controlWakeup();
    for (;;) {
      // Read before the stop flag: the stop's notify then ends the wait below.
      const std::uint32_t seen = wake.value();
      if (stop_pipeline.load(std::memory_order_relaxed)) break;
      if (starved(ServiceThread::kControl)) continue;
      const std::int64_t now = clock.nowNs();
      if (schedule.due(now, service.estimatePending(), control_summary)) {
        service.controlStep(now, control_summary.control_deadline_misses);
        schedule.stepped(clock.nowNs());
      } else {
        // Until a new estimate or the next period, whichever comes first.
        (void)wake.waitUntil(seen, monotonicDeadline(clock, schedule.nextWakeNs()));
      }
    }
    control_loop = schedule.stats();
  });
  rt::DeadlineStats can_loop;
  std::thread can([&] {
    started("can");
    Wakeup& wake = service.canWakeup();
    rt::LoopTimer timer = periodTimer(options.can_period_ns);
    timer.start(clock.nowNs());
    for (;;) {
      const std::uint32_t seen = wake.value();
      if (stop_can.load(std::memory_order_relaxed)) break;
      if (starved(ServiceThread::kCan)) continue;
      // On the bus's grid (a cycle), and at once on a new demand (a step off the grid, which
      // begins no cycle: LoopTimer ignores its end).
      const std::int64_t now = clock.nowNs();
      const bool cycle = now >= timer.nextWakeNs();
      if (cycle) (void)timer.beginCycle(now);
      service.canStep(now);
      if (cycle) (void)timer.endCycle(clock.nowNs());
      (void)wake.waitUntil(seen, monotonicDeadline(clock, timer.nextWakeNs()));
    }
    can_loop = timer.stats();
    // Every way out of the run ends here: zero to the thrusters, disarmed.
    service.stopThrusters(clock.nowNs());
  });
  // The records (telemetry file, state changes) are drained by a thread of their own, so
  // that file I/O runs under threads.telemetry's policy, below the loop's.
  std::atomic<bool> stop_telemetry{false};
  std::thread telemetry([&] {
    started("telemetry");
    while (!stop_telemetry.load(std::memory_order_relaxed)) {
      drainRecords(service, options);
      service.slowStep();
      sleepNs(20'000'000);
    }
  });
  KeepAlive keepalive(options);
  while (!stop.load(std::memory_order_relaxed) && !service.restartRequested() &&
         (options.duration_ns <= 0 || clock.nowNs() - t0 < options.duration_ns)) {
    keepalive.check(service.heartbeats().sample(), clock.nowNs(), summary);
    sleepNs(kMonitorPeriodNs);
  }
  stop_pipeline.store(true);
  // The tracker and control threads may be asleep until their next poll or period.
  service.trackerWakeup().notify();
  service.controlWakeup().notify();
  vision.join();
  for (int i = 0; i < num_helpers; ++i) helpers[static_cast<std::size_t>(i)].join();
  tracker.join();
  control.join();
  // One more CAN cycle sees the controller's last demand; then the CAN thread stops it.
  stop_can.store(true);
  service.canWakeup().notify();
  can.join();
  stop_telemetry.store(true);
  telemetry.join();
  drainRecords(service, options);
  service.recordLoopStats(control_loop, can_loop);
  summary.control_deadline_misses = control_summary.control_deadline_misses;
  summary.control_cycles = control_summary.control_cycles;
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
  // The notifications only (systemd's watchdog runs on the wall clock, the loop on the
  // world's): nothing the service steps on reads this clock, so the run stays bit for bit.
  const hal::SteadyClock wall;
  std::int64_t next_keepalive_ns = 0;
  bool ready = false;
  while (!stop.load(std::memory_order_relaxed) && !service.restartRequested() &&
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
    service.slowStep();
    // One thread: each tick is every step having run (or been starved on purpose).
    if (!ready) {
      ready = true;
      if (options.on_ready) options.on_ready();
    }
    if (options.on_keepalive && wall.nowNs() >= next_keepalive_ns) {
      options.on_keepalive();
      ++summary.keepalives;
      next_keepalive_ns = wall.nowNs() + options.keepalive_period_ns;
    }
  }
  service.stopThrusters(clock.nowNs());
  drainRecords(service, options);
  service.recordLoopStats(schedule.stats(), rt::DeadlineStats{});
  summary.ran_ns = clock.nowNs() - t0;
  return summary;
}

}  // namespace ssl::auv_homing
