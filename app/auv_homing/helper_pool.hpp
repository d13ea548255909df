// HelperPool: the vision thread's helper threads, as a ParallelFor for the detector.
#pragma once

#include <atomic>
#include <cstdint>

#include "detect/parallel_for.hpp"
#include "wakeup.hpp"

namespace ssl::auv_homing {

// The threads are the runner's (runThreads starts them, each calling serve()); the pool only
// hands them work. run() never waits for a helper to start: the calling thread claims the
// work items too, one at a time, so with no helper serving, or one that is asleep or
// preempted, it does them all itself, as the serial code would (the lock-step runner has no
// helpers at all). It waits only for the items a helper has already claimed, at most one per
// helper. No locks: the items are claimed with a compare-and-swap on one 64-bit word that
// also carries the job's generation and size, so a helper that wakes late cannot take an
// item of a job that has already ended; a Wakeup (futex) wakes the helpers and the caller.
class HelperPool final : public detect::ParallelFor {
 public:
  // The most helper threads a service starts (vision.helper_threads).
  static constexpr int kMaxHelpers = 7;

  HelperPool() = default;

  // From one thread at a time (the vision thread). n in [0, 65535].
  void run(int n, Task fn, void* ctx) noexcept override;
  // Wakes the helpers ahead of a run(): each then polls for the job for up to 1 ms before it
  // sleeps again (a futex wake-up costs more than a band here).
  void prepare() noexcept override;

  // A helper thread's loop: does the work items it can claim, sleeps on the pool's wake-up
  // between jobs (looking at `stop` at least every millisecond), returns once `stop` is set.
  void serve(const std::atomic<bool>& stop) noexcept;

  // Helper threads inside serve() right now.
  [[nodiscard]] int serving() const noexcept { return serving_.load(std::memory_order_relaxed); }
  // Work items done by helpers (not by the caller) since the start: whether they help.
  [[nodiscard]] std::uint64_t helped() const noexcept {
    return helped_.load(std::memory_order_relaxed);
  }

 private:
  // Claims the next item of the current job: its index, or -1 when none is left.
  int claim() noexcept;
  // Runs claimed items until none is left; returns how many it ran.
  int drain() noexcept;

  // generation << 32 | size << 16 | next item.
  std::atomic<std::uint64_t> work_{0};
  std::atomic<int> done_{0};  // items of the current job finished
  std::uint32_t generation_ = 0;
  int size_ = 0;
  detect::ParallelFor::Task fn_ = nullptr;
  void* ctx_ = nullptr;
  Wakeup job_wake_;   // caller -> helpers: a job was published
  Wakeup done_wake_;  // helper -> caller: it finished the job's last item
  std::atomic<int> serving_{0};
  std::atomic<std::uint64_t> helped_{0};
};

}  // namespace ssl::auv_homing
