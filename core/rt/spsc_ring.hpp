// SpscRing<T, N>: a wait-free single-producer single-consumer ring of fixed capacity N.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "rt/cache_line.hpp"

namespace ssl::rt {

// A bounded FIFO between exactly one producer thread and one consumer thread, for streams
// (IMU samples, observations). Modelled on ETL's queue_spsc_atomic<T, N> with what it lacks:
// the producer's and the consumer's indices sit on separate cache lines, each side caches the
// other's index so the common case touches only its own line, and a full ring counts the
// message it drops.
//
// - Capacity N (a power of two, >= 2) is a template parameter; all N slots are usable. The
//   storage is inside the object: nothing is allocated, ever.
// - tryPush / tryPop are wait-free: a bounded number of steps, no locks, no retry loops.
// - A push on a full ring drops the new message (the producer must never block: the
//   consumer is the one that fell behind) and counts it in dropped().
// - The indices run freely and wrap modulo 2^64 (2^32 on 32-bit targets); N divides the
//   modulus, so the wrap is harmless.
//
// Thread roles: the methods under "Producer" may be called only by the producer thread, those
// under "Consumer" only by the consumer thread; each says which answers are exact for whom.
// Which threads play the roles may change only across a synchronisation point (e.g. a
// thread join), never concurrently.
template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscRing capacity must be a power of two >= 2");
  static_assert(std::is_nothrow_default_constructible_v<T>,
                "SpscRing slots are constructed up front: T needs a noexcept default constructor");
  static_assert(std::is_nothrow_move_assignable_v<T>,
                "SpscRing moves values out of slots: move assignment must not throw");
  static_assert(std::atomic<std::size_t>::is_always_lock_free);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  using value_type = T;
  static constexpr std::size_t kCapacity = N;

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // ---- Producer ---------------------------------------------------------------------------

  // Appends a copy of `value`. Returns false, and counts one drop, when the ring is full.
  // A true return is exact: the message will be seen by the consumer.
  bool tryPush(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    return tryPushWith([&value](T& slot) { slot = value; });
  }
  bool tryPush(T&& value) noexcept {
    return tryPushWith([&value](T& slot) { slot = std::move(value); });
  }

  // Fills the next free slot in place with `fill(T& slot)` (no temporary for large messages;
  // the slot holds an older message that `fill` must overwrite completely). Returns false and
  // counts one drop, without calling `fill`, when the ring is full. If `fill` throws, nothing
  // is published.
  template <typename Fill>
  bool tryPushWith(Fill&& fill) noexcept(noexcept(std::forward<Fill>(fill)(std::declval<T&>()))) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == N) {
      // Acquire: the consumer's reads of the slot we are about to reuse happened before.
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == N) {
        // Only this thread writes the counter: a plain increment, no read-modify-write.
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    std::forward<Fill>(fill)(slots_[head & kMask]);
    // Release: the slot's content (and any earlier drop count) is visible with the index.
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Free slots as the producer sees them: exact or an underestimate (the consumer may have
  // freed more since), so a push of that many messages will succeed. Reads the consumer's
  // index (a cache-line transfer) only when the cached copy says the ring is full.
  [[nodiscard]] std::size_t freeSlots() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == N) tail_cache_ = tail_.load(std::memory_order_acquire);
    return N - (head - tail_cache_);
  }

  // ---- Consumer ---------------------------------------------------------------------------

  // Moves the oldest message into `*out`. Returns false when the ring is empty. A true return
  // is exact; a false one means empty at the time of the check.
  bool tryPop(T* out) noexcept {
    T* slot = front();
    if (slot == nullptr) return false;
    *out = std::move(*slot);
    popFront();
    return true;
  }

  // The oldest message, read in place, or nullptr when empty. It stays valid, and is not
  // overwritten by the producer, until popFront().
  [[nodiscard]] T* front() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      // Acquire: the producer's writes of the slot happened before.
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return &slots_[tail & kMask];
  }

  // Releases the slot front() returned. Precondition: front() returned non-null since the
  // last popFront().
  void popFront() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    // Release: our reads of the slot happen before the producer may reuse it.
    tail_.store(tail + 1, std::memory_order_release);
  }

  // Messages waiting, as the consumer sees them: exact or an underestimate (the producer may
  // have pushed more since), so that many pops will succeed. Reads the producer's index only
  // when the cached copy says the ring is empty.
  [[nodiscard]] std::size_t sizeApprox() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) head_cache_ = head_.load(std::memory_order_acquire);
    return head_cache_ - tail;
  }

  // ---- Either thread ----------------------------------------------------------------------

  // Messages dropped because the ring was full, since construction. Exact for the producer.
  // For the consumer it is a lower bound that includes every drop that happened before the
  // push of any message it has popped: once it pops message k, it knows about all drops
  // that preceded k (the release/acquire pair on the producer index carries the count).
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::size_t kMask = N - 1;

  // Producer line: the index it writes (next slot to fill), its cache of the consumer's index
  // and the drop counter (only the producer writes either).
  alignas(kCacheLineBytes) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer line: the index it writes (next slot to read) and its cache of head_.
  alignas(kCacheLineBytes) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;
  // The slots start on a line of their own so that neither index shares a line with data.
  alignas(kCacheLineBytes) std::array<T, N> slots_{};
};

}  // namespace ssl::rt
