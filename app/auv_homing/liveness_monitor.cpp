// LivenessMonitor: each thread's last progress, as the heartbeat samples show it.
#include "liveness_monitor.hpp"

#include <algorithm>

namespace ssl::auv_homing {
namespace {

constexpr std::size_t kTracker = static_cast<std::size_t>(ServiceThread::kTracker);

}  // namespace

LivenessBudgets livenessBudgetsFor(std::int64_t frame_period_ns, std::int64_t vision_wait_ns,
                                   std::int64_t control_period_ns, std::int64_t can_period_ns) {
  auto atLeastFloor = [](std::int64_t ns) { return std::max(ns, kMinLivenessBudgetNs); };
  LivenessBudgets b;
  b.vision_ns = atLeastFloor(std::max(5 * frame_period_ns, 2 * vision_wait_ns));
  b.tracker_ns = atLeastFloor(5 * frame_period_ns);
  b.control_ns = atLeastFloor(5 * control_period_ns);
  b.can_ns = atLeastFloor(20 * can_period_ns);
  return b;
}

LivenessMonitor::LivenessMonitor(const LivenessBudgets& budgets)
    : budget_ns_{budgets.vision_ns, budgets.tracker_ns, budgets.control_ns, budgets.can_ns} {}

void LivenessMonitor::observe(const HeartbeatSample& s, std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  for (std::size_t i = 0; i < kServiceThreads; ++i) {
    const bool advanced = have_last_ ? s.beats[i] != last_.beats[i] : s.beats[i] > 0;
    if (i == kTracker) {
      // Its step runs on every poll, idle or not: what proves it is the observations. Idle
      // (every one handed over has been taken) or one taken since the last sample.
      const bool took = have_last_ && s.observations_consumed != last_.observations_consumed;
      if (s.beats[i] > 0 && (took || s.observations_consumed >= s.observations_pushed)) {
        progress_ns_[i] = now_ns;
      }
    } else if (advanced) {
      progress_ns_[i] = now_ns;
    }
    ran_[i] = ran_[i] || s.beats[i] > 0;
  }
  last_ = s;
  have_last_ = true;
}

bool LivenessMonitor::allRanOnce() const noexcept {
  return std::all_of(ran_.begin(), ran_.end(), [](bool r) { return r; });
}

bool LivenessMonitor::live(ServiceThread t) const noexcept {
  const auto i = static_cast<std::size_t>(t);
  return ran_[i] && now_ns_ - progress_ns_[i] <= budget_ns_[i];
}

bool LivenessMonitor::allLive() const noexcept {
  for (std::size_t i = 0; i < kServiceThreads; ++i) {
    if (!live(static_cast<ServiceThread>(i))) return false;
  }
  return true;
}

}  // namespace ssl::auv_homing
