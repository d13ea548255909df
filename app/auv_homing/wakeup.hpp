// Wakeup: an event counter a thread can sleep on until a producer signals it or a timeout.
#pragma once

#include <atomic>
#include <cstdint>

namespace ssl::auv_homing {

// The service's threads hand data over through lock-free rings and triple buffers; a
// Wakeup only tells the consumer that something is there, so that it does not have to poll
// on a sleep quantum (the 0.5-1 ms quanta added up to ~2 ms of the frame-to-thruster
// latency, measured by service-bench). The producer's notify() never blocks: one atomic
// increment, and a FUTEX_WAKE system call only when a consumer is asleep. Linux futex, since
// C++20's atomic::wait has no timeout and the consumers must also run on their own clocks
// (the controller's period, the CAN thread's keep-alive).
//
// Use, consumer side (read the value before looking at the data, so that a notify between
// the look and the wait is not lost):
//   const std::uint32_t seen = wake.value();
//   if (!consume()) wake.waitFor(seen, 1'000'000);
class Wakeup {
 public:
  [[nodiscard]] std::uint32_t value() const noexcept {
    return seq_.load(std::memory_order_seq_cst);
  }

  // Wait-free for the producer (one system call at most, which does not block).
  void notify() noexcept;

  // Returns once value() != seen, or after timeout_ns (> 0), or on a spurious wake-up:
  // false only when the whole timeout passed with no notify.
  bool waitFor(std::uint32_t seen, std::int64_t timeout_ns) noexcept;

  // Returns once value() != seen, or at deadline_ns on CLOCK_MONOTONIC (absolute), or on a
  // spurious wake-up: false only when the deadline passed with no notify (at once if it
  // already has). A fixed-rate loop sleeps on its next grid point with this: an absolute
  // deadline does not move with the time the thread took to get here, so the period does not
  // drift (FUTEX_WAIT_BITSET, whose timeout is absolute, with FUTEX_BITSET_MATCH_ANY so that
  // notify()'s plain FUTEX_WAKE wakes it).
  bool waitUntil(std::uint32_t seen, std::int64_t deadline_ns) noexcept;

 private:
  std::atomic<std::uint32_t> seq_{0};
  std::atomic<std::uint32_t> waiters_{0};
};

// CLOCK_MONOTONIC now, ns: the time base of waitUntil's deadline.
[[nodiscard]] std::int64_t monotonicNowNs() noexcept;

}  // namespace ssl::auv_homing
