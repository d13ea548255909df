// LivenessMonitor: whether each service thread advanced within its budget (the watchdog's proof).
#pragma once

#include <array>
#include <cstdint>

#include "heartbeats.hpp"

namespace ssl::auv_homing {

// How long each thread may go without advancing before the loop is called stalled (ns).
// From each thread's period (livenessBudgetsFor): a few of them, and never under
// kMinLivenessBudgetNs.
struct LivenessBudgets {
  std::int64_t vision_ns = 500'000'000;   // passes through visionStep (a frame, or a timeout)
  std::int64_t tracker_ns = 500'000'000;  // the oldest observation it has not taken
  std::int64_t control_ns = 250'000'000;  // controller steps
  std::int64_t can_ns = 50'000'000;       // CAN steps
};

// The floor: the monitor samples the heartbeats every ~10 ms (runThreads), so a budget must
// span several samples for a beat the scheduler delayed by a sample or two not to read as a
// stall.
inline constexpr std::int64_t kMinLivenessBudgetNs = 50'000'000;

// The budgets for these periods: vision 5 frame periods and at least twice the vision
// thread's acquire timeout (`vision_wait_ns`: with no frame coming it beats once per
// timeout); the tracker 5 frame periods (it must have taken every observation older than
// that); control 5 control periods; CAN 20 bus periods. Each at least kMinLivenessBudgetNs.
LivenessBudgets livenessBudgetsFor(std::int64_t frame_period_ns, std::int64_t vision_wait_ns,
                                   std::int64_t control_period_ns, std::int64_t can_period_ns);

// Fed heartbeat samples with their time (one thread, the monitor's), it tells which threads
// advanced within their budget. Vision, control and CAN are live while their beat changed
// within the budget. The tracker advances on observations, so with no frame it has nothing to
// do: it is live while it is idle (it has taken every observation handed over) or took one
// within the budget; it is stalled when an observation has waited longer than the budget.
// A thread that has not run yet (no beat) is not live. Pure logic: time is passed in.
class LivenessMonitor {
 public:
  explicit LivenessMonitor(const LivenessBudgets& budgets);

  void observe(const HeartbeatSample& sample, std::int64_t now_ns) noexcept;

  // Every thread has run its step at least once (the READY=1 condition).
  [[nodiscard]] bool allRanOnce() const noexcept;
  // At the last observe().
  [[nodiscard]] bool live(ServiceThread t) const noexcept;
  [[nodiscard]] bool allLive() const noexcept;

 private:
  std::array<std::int64_t, kServiceThreads> budget_ns_{};
  std::array<std::int64_t, kServiceThreads> progress_ns_{};  // last sample it was seen advancing
  std::array<bool, kServiceThreads> ran_{};
  HeartbeatSample last_;
  std::int64_t now_ns_ = 0;
  bool have_last_ = false;
};

}  // namespace ssl::auv_homing
