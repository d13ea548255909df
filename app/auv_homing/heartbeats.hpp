// Heartbeats: one counter per service thread, which only that thread advances.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "rt/cache_line.hpp"

namespace ssl::auv_homing {

// The service's threads, as the liveness monitor and the starvation hook name them.
enum class ServiceThread : std::uint8_t { kVision, kTracker, kControl, kCan };
inline constexpr std::size_t kServiceThreads = 4;

// What a monitor reads: each thread's count of passes through its step, and the two counts
// that tell an idle tracker from a stalled one.
struct HeartbeatSample {
  std::array<std::uint64_t, kServiceThreads> beats{};  // indexed by ServiceThread
  std::uint64_t observations_pushed = 0;               // vision -> tracker, handed over
  std::uint64_t observations_consumed = 0;             // taken by the tracker
};

// Each counter has one writer (the thread whose step it counts) and is read by the monitor:
// a relaxed load and store (no read-modify-write, no lock), each on its own cache line so
// that a beat does not invalidate another thread's line. The values only say "this thread got
// this far": nothing else is published through them, so relaxed ordering is enough.
class Heartbeats {
 public:
  // Only the thread `t` calls this (once per pass through its step).
  void beat(ServiceThread t) noexcept { bump(beats_[static_cast<std::size_t>(t)]); }
  // Vision thread: an observation is in the tracker's ring.
  void observationPushed() noexcept { bump(pushed_); }
  // Tracker thread: it has taken one out.
  void observationConsumed() noexcept { bump(consumed_); }

  // Any thread. The pushed count is read before the consumed one: consumed >= pushed then
  // means the tracker had taken every observation handed over before this call.
  [[nodiscard]] HeartbeatSample sample() const noexcept {
    HeartbeatSample s;
    for (std::size_t i = 0; i < kServiceThreads; ++i) s.beats[i] = load(beats_[i]);
    s.observations_pushed = load(pushed_);
    s.observations_consumed = load(consumed_);
    return s;
  }

 private:
  struct alignas(rt::kCacheLineBytes) Counter {
    std::atomic<std::uint64_t> n{0};
  };
  static void bump(Counter& c) noexcept {
    c.n.store(c.n.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  static std::uint64_t load(const Counter& c) noexcept {
    return c.n.load(std::memory_order_relaxed);
  }

  std::array<Counter, kServiceThreads> beats_;
  Counter pushed_;
  Counter consumed_;
};

}  // namespace ssl::auv_homing
