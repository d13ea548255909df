// SpscRing: a fixed-capacity, lock-free single-producer single-consumer queue (adapters' use).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace ssl::sim {

// One thread pushes, one thread pops; neither ever waits or allocates. Capacity is N - 1
// items (one slot tells full from empty); N must be a power of two. Head and tail sit on
// separate cache lines so the two threads do not share one. The homing service's rings
// (core/rt, #6) are the general ones; this one only carries frames across the simulator's
// HAL boundary.
template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "N must be a power of two");

 public:
  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer thread. False when full (the item is not queued).
  bool push(const T& item) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) & (N - 1);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    items_[head] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Consumer thread. False when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = items_[tail];
    tail_.store((tail + 1) & (N - 1), std::memory_order_release);
    return true;
  }

  // Exact in the consumer thread (it may grow meanwhile), a snapshot elsewhere.
  [[nodiscard]] bool empty() const {
    return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() { return N - 1; }

 private:
  alignas(64) std::atomic<std::size_t> head_{0};  // written by the producer
  alignas(64) std::atomic<std::size_t> tail_{0};  // written by the consumer
  alignas(64) std::array<T, N> items_{};
};

}  // namespace ssl::sim
