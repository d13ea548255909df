// Seqlock<T>: latest-value handoff from one writer to any number of readers.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "rt/cache_line.hpp"

namespace ssl::rt {

// For a small value read by several threads (the vehicle's latest attitude and depth, read
// by the tracker, the controller and telemetry), where TripleBuffer's single consumer does
// not fit. The writer is wait-free and never waits for readers; a reader retries if a write
// overlapped its copy, so readers are lock-free, not wait-free: use it for values written at
// a modest rate (tens to hundreds of Hz), where a read overlapping a write is rare.
//
// A sequence counter is odd while a write is in progress. The value is stored as 64-bit
// atomic words (relaxed loads and stores, ordered by acquire/release on the counter and on
// the words), so the concurrent copy is not a data race in the C++ memory model and
// ThreadSanitizer checks it without suppressions (Boehm, "Can seqlocks get along with
// programming language memory models?", 2012, the variant without fences).
//
// T must be trivially copyable. One writer thread only; readers from any thread.
template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock<T> copies T as raw words");
  static_assert(std::is_default_constructible_v<T>, "Seqlock<T> needs a default constructor");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  Seqlock() noexcept {
    store(T{});
    sequence_.store(0, std::memory_order_relaxed);
  }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Writer: replaces the value. Wait-free. One writer thread only.
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> buf{};
    std::memcpy(buf.data(), &value, sizeof(T));
    const std::uint64_t s = sequence_.load(std::memory_order_relaxed);
    sequence_.store(s + 1, std::memory_order_relaxed);
    // Release on each word: a reader that sees any new word also sees the odd counter.
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_release);
    sequence_.store(s + 2, std::memory_order_release);
  }

  // Reader: one attempt. Copies a consistent value to `*out` and returns true, or returns
  // false (and leaves `*out` alone) when a write overlapped. `*generation` (if not null) gets
  // the number of stores the value reflects (0: the initial value).
  bool tryLoad(T* out, std::uint64_t* generation = nullptr) const noexcept {
    const std::uint64_t s0 = sequence_.load(std::memory_order_acquire);
    if ((s0 & 1U) != 0) return false;
    std::array<std::uint64_t, kWords> buf{};
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_acquire);
    if (sequence_.load(std::memory_order_relaxed) != s0) return false;
    std::memcpy(static_cast<void*>(out), buf.data(), sizeof(T));  // T is trivially copyable
    if (generation != nullptr) *generation = s0 / 2;
    return true;
  }

  // Reader: retries tryLoad until it succeeds (lock-free: it only loops while the writer
  // keeps writing).
  T load(std::uint64_t* generation = nullptr) const noexcept {
    T out{};
    while (!tryLoad(&out, generation)) {
    }
    return out;
  }

  // Stores so far (the writer's count; a reader may see a slightly older one).
  [[nodiscard]] std::uint64_t generation() const noexcept {
    return sequence_.load(std::memory_order_acquire) / 2;
  }

 private:
  static constexpr std::size_t kWords =
      (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

  alignas(kCacheLineBytes) std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace ssl::rt
