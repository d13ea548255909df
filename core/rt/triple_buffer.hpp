// TripleBuffer<T>: latest-value handoff from one producer to one consumer, with generations.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "rt/cache_line.hpp"

namespace ssl::rt {

// For data where only the newest value matters (the tracker's estimate, ROI hints): the
// producer publishes whenever it likes and never waits; the consumer takes the newest
// published value when it likes and never waits; neither ever sees a half-written value.
//
// Three slots: the producer owns one (back), the consumer owns one (front), and the third
// (middle) holds the latest published value. Publishing swaps back and middle in one atomic
// exchange and sets a "fresh" bit; the consumer swaps front and middle only when the bit is
// set. Both sides are wait-free (one exchange each, no loops), and a slot is never accessed
// by both threads at once, so values cannot tear whatever their size.
//
// Every publish stamps the value with a generation (1, 2, 3...). The consumer learns whether
// it got a new value and how many generations it skipped (published but overwritten before
// it looked), which is how a controller notices it is running on a stale or thinned stream.
//
// Thread roles as in SpscRing: "Producer" methods from the producer thread only, "Consumer"
// methods from the consumer thread only.
template <typename T>
class TripleBuffer {
  static_assert(std::is_default_constructible_v<T>, "TripleBuffer<T> needs a default constructor");
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);

 public:
  // What the consumer's update() found.
  struct Update {
    bool is_new = false;           // a value published since the last update() is now read()
    std::uint64_t generation = 0;  // generation of read(); 0: nothing was ever published
    std::uint64_t skipped = 0;     // generations published and overwritten unseen, this call
  };

  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // ---- Producer ---------------------------------------------------------------------------

  // The slot to fill before publish(). It holds an older value (not necessarily the last one
  // published): overwrite every field that matters.
  [[nodiscard]] T& writeBuffer() noexcept { return slots_[back_].value; }

  // Publishes the write buffer as the newest value and returns its generation. Wait-free.
  std::uint64_t publish() noexcept {
    const std::uint64_t generation = next_generation_++;
    slots_[back_].generation = generation;
    // acq_rel: release publishes the slot's content; acquire makes the consumer's last reads
    // of the slot we get back happen before we write it.
    back_ = static_cast<std::uint8_t>(
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel) &
        kIndex);
    return generation;
  }

  // Copies `value` into the write buffer and publishes it.
  std::uint64_t write(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    writeBuffer() = value;
    return publish();
  }

  // Generations published so far. Exact for the producer.
  [[nodiscard]] std::uint64_t published() const noexcept { return next_generation_ - 1; }

  // ---- Consumer ---------------------------------------------------------------------------

  // Takes the newest published value, if there is one the consumer has not taken yet, as
  // read(). Wait-free. is_new == false means nothing was published since the last update()
  // (exact at the time of the check) and read() is unchanged.
  Update update() noexcept {
    Update u;
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint64_t before = slots_[front_].generation;
      front_ =
          static_cast<std::uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndex);
      u.is_new = true;
      u.skipped = slots_[front_].generation - before - 1;
    }
    u.generation = slots_[front_].generation;
    return u;
  }

  // The value taken by the last update() (a default-constructed T before the first
  // publish). Stays valid and unchanged until the next update().
  [[nodiscard]] const T& read() const noexcept { return slots_[front_].value; }

  // Generation of read(); 0 before anything was taken.
  [[nodiscard]] std::uint64_t generation() const noexcept { return slots_[front_].generation; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  struct alignas(kCacheLineBytes) Slot {
    T value{};
    std::uint64_t generation = 0;
  };

  std::array<Slot, 3> slots_{};
  // Index of the middle slot, | kFresh when it holds a value the consumer has not taken.
  alignas(kCacheLineBytes) std::atomic<std::uint8_t> middle_{2};
  // Producer-only state.
  alignas(kCacheLineBytes) std::uint8_t back_ = 1;
  std::uint64_t next_generation_ = 1;
  // Consumer-only state.
  alignas(kCacheLineBytes) std::uint8_t front_ = 0;
};

}  // namespace ssl::rt
