// LoopTimer: the fixed grid, the skip catch-up policy and the deadline statistics.
#include "rt/loop_timer.hpp"

#include <algorithm>
#include <string>

namespace ssl::rt {

void DeadlineStats::merge(const DeadlineStats& other) noexcept {
  cycles += other.cycles;
  skipped_cycles += other.skipped_cycles;
  overruns += other.overruns;
  early_wakeups += other.early_wakeups;
  late_starts += other.late_starts;
  worst_lateness_ns = std::max(worst_lateness_ns, other.worst_lateness_ns);
  wake_latency.merge(other.wake_latency);
  execution.merge(other.execution);
}

Result<LoopTimer> LoopTimer::create(std::int64_t period_ns) {
  if (period_ns <= 0) {
    return Error{"period_ns: must be > 0, got " + std::to_string(period_ns)};
  }
  return LoopTimer(period_ns);
}

void LoopTimer::start(std::int64_t now_ns) noexcept {
  start_ns_ = now_ns;
  next_ns_ = now_ns;
  next_cycle_ = 0;
  started_ = true;
  in_cycle_ = false;
  stats_ = DeadlineStats{};
}

CycleTiming LoopTimer::beginCycle(std::int64_t now_ns) noexcept {
  if (!started_) start(now_ns);
  CycleTiming c;
  c.cycle = next_cycle_;
  c.scheduled_ns = next_ns_;
  if (now_ns < next_ns_) {
    ++stats_.early_wakeups;
  } else {
    stats_.worst_lateness_ns = std::max(stats_.worst_lateness_ns, now_ns - next_ns_);
  }
  if (now_ns - next_ns_ >= period_ns_) {
    // Skip policy: run the latest grid point not after now.
    const auto behind = static_cast<std::uint64_t>((now_ns - next_ns_) / period_ns_);
    c.skipped = behind;
    c.cycle += behind;
    c.scheduled_ns += static_cast<std::int64_t>(behind) * period_ns_;
    stats_.skipped_cycles += behind;
    ++stats_.late_starts;
  }
  c.deadline_ns = c.scheduled_ns + period_ns_;
  c.lateness_ns = now_ns > c.scheduled_ns ? now_ns - c.scheduled_ns : 0;
  stats_.wake_latency.record(c.lateness_ns);
  ++stats_.cycles;
  next_cycle_ = c.cycle + 1;
  next_ns_ = c.deadline_ns;
  begin_ns_ = now_ns;
  deadline_ns_ = c.deadline_ns;
  in_cycle_ = true;
  return c;
}

bool LoopTimer::endCycle(std::int64_t now_ns) noexcept {
  if (!in_cycle_) return false;
  in_cycle_ = false;
  stats_.execution.record(now_ns - begin_ns_);
  const bool overran = now_ns > deadline_ns_;
  if (overran) ++stats_.overruns;
  return overran;
}

}  // namespace ssl::rt
