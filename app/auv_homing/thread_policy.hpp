// ThreadPolicy: how one service thread is scheduled (policy, priority, CPU), as configured.
#pragma once

#include <cstdint>
#include <string>

namespace ssl::auv_homing {

enum class SchedPolicy : std::uint8_t {
  kOther,  // SCHED_OTHER: the normal time-sharing scheduler (priority must be 0)
  kFifo,   // SCHED_FIFO: real-time, runs until it blocks or a higher priority preempts it
};

// "other" / "fifo" (the configuration's spelling).
constexpr const char* schedPolicyName(SchedPolicy policy) {
  return policy == SchedPolicy::kFifo ? "fifo" : "other";
}

// A plain value type (no OS headers), so the configuration can hold it; rt_setup.hpp
// applies it to the calling thread.
struct ThreadPolicy {
  std::string name;  // the thread's role ("vision"): messages name it, and it becomes the
                     // thread's name (truncated to 15 characters) as ps and top show it
  SchedPolicy sched = SchedPolicy::kOther;
  int priority = 0;  // kFifo: 1..99 (higher preempts lower); kOther: 0
  int cpu = -1;      // pin to this CPU (0-based); -1: any CPU the process may use
};

}  // namespace ssl::auv_homing
