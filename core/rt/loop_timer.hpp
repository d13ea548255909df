// LoopTimer: deadlines of a fixed-period loop and its deadline statistics; time is passed in.
#pragma once

#include <cstdint>

#include "base/result.hpp"
#include "rt/latency_histogram.hpp"

namespace ssl::rt {

// What the loop measured (cycles, misses, latencies). Mergeable, e.g. to sum several runs.
struct DeadlineStats {
  std::uint64_t cycles = 0;          // cycles run (beginCycle calls)
  std::uint64_t skipped_cycles = 0;  // grid cycles never run: the loop woke a period or more late
  std::uint64_t overruns = 0;        // cycles whose work ended after their deadline
  std::uint64_t early_wakeups = 0;   // beginCycle before the cycle's scheduled time
  // Cycles that started a period or more after the grid point that was due (each skipped
  // one or more grid points): the loop's overruns as a thread sees them, whatever made it
  // late (its own work, the scheduler, a stall).
  std::uint64_t late_starts = 0;
  // The worst of (start of a cycle - the grid point that was due), ns: before the skip, so a
  // loop that woke 3.5 periods late reports 3.5 periods (wake_latency holds the lateness
  // against the grid point that ran instead, under a period).
  std::int64_t worst_lateness_ns = 0;
  LatencyHistogram wake_latency;  // start of the work - scheduled time (ns)
  LatencyHistogram execution;     // end of the work - start of the work (ns)

  void merge(const DeadlineStats& other) noexcept;
};

// One cycle, as beginCycle() reports it.
struct CycleTiming {
  std::uint64_t cycle = 0;        // index of this cycle on the grid start + k * period
  std::int64_t scheduled_ns = 0;  // start + cycle * period
  std::int64_t deadline_ns = 0;   // scheduled + period: end the work by then; the next wake-up
  std::int64_t lateness_ns = 0;   // now - scheduled (0 for an early wake-up)
  std::uint64_t skipped = 0;      // grid cycles skipped just before this one
};

// The timing of a loop that runs every `period`: the thread asks it when to wake, tells it
// when it woke and when the work ended, and it keeps the grid and the statistics. It reads
// no clock and sleeps on nothing (core does no OS calls): the caller passes CLOCK_MONOTONIC
// times in and does the sleeping (clock_nanosleep TIMER_ABSTIME on nextWakeNs()).
//
//   LoopTimer timer = *LoopTimer::create(50'000'000);  // 20 Hz
//   timer.start(now());
//   for (;;) {
//     sleepUntil(timer.nextWakeNs());
//     const CycleTiming c = timer.beginCycle(now());
//     work();
//     timer.endCycle(now());
//   }
//
// The cycles sit on a fixed grid, start + k * period, so the rate does not drift with the
// work's duration or the wake-up latency. Each cycle's deadline is the next grid point.
//
// Catch-up policy: skip. When the loop wakes a whole period or more late (the work overran
// by more than a period, or the thread was not scheduled), the missed grid points are not
// run back to back: the cycle that runs is the latest grid point not after `now`, the ones
// before it are counted in skipped_cycles, and the grid's phase is kept. A controller gains
// nothing from running twice on the same stale inputs, and a burst of catch-up cycles would
// delay the next on-time one. A wake-up less than a period late is not a skip: that cycle
// runs late (wake_latency) and still has until its deadline to finish.
class LoopTimer {
 public:
  // Refuses a period <= 0 ("period_ns: must be > 0, got X").
  static Result<LoopTimer> create(std::int64_t period_ns);

  // Starts the grid: the first cycle is scheduled at `now_ns` (so it runs at once). Resets the
  // statistics. Calling beginCycle() first starts the grid at that call's time.
  void start(std::int64_t now_ns) noexcept;

  // When the thread should wake up for the next cycle (absolute, ns).
  [[nodiscard]] std::int64_t nextWakeNs() const noexcept { return next_ns_; }

  // The loop woke up at `now_ns` and starts a cycle's work. An early call (a spurious
  // wake-up, a clock that stepped back) runs the scheduled cycle anyway and counts it in
  // early_wakeups; sleeping again is the caller's choice.
  CycleTiming beginCycle(std::int64_t now_ns) noexcept;

  // The cycle's work ended at `now_ns`. Returns true if it overran its deadline (ended after
  // it; ending exactly on it is on time).
  bool endCycle(std::int64_t now_ns) noexcept;

  [[nodiscard]] std::int64_t periodNs() const noexcept { return period_ns_; }
  [[nodiscard]] const DeadlineStats& stats() const noexcept { return stats_; }

 private:
  explicit LoopTimer(std::int64_t period_ns) : period_ns_(period_ns) {}

  std::int64_t period_ns_;
  std::int64_t start_ns_ = 0;
  std::int64_t next_ns_ = 0;      // scheduled time of the next cycle
  std::uint64_t next_cycle_ = 0;  // its index
  std::int64_t begin_ns_ = 0;     // start of the current cycle's work
  std::int64_t deadline_ns_ = 0;  // the current cycle's deadline
  bool started_ = false;
  bool in_cycle_ = false;
  DeadlineStats stats_;
};

}  // namespace ssl::rt
