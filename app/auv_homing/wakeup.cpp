// Wakeup on the Linux futex system call.
#include "wakeup.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

namespace ssl::auv_homing {
namespace {

// The futex word is the atomic's value: std::atomic<std::uint32_t> is lock-free and has the
// size and alignment of std::uint32_t on Linux (checked below), which is what the kernel reads.
static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

std::uint32_t* word(std::atomic<std::uint32_t>& a) {
  return reinterpret_cast<std::uint32_t*>(&a);  // NOLINT(*-reinterpret-cast): the futex ABI
}

timespec timespecOf(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

}  // namespace

void Wakeup::notify() noexcept {
  seq_.fetch_add(1, std::memory_order_seq_cst);
  // seq_cst on both sides: either the waiter sees the new value before sleeping, or this
  // load sees the waiter and wakes it.
  if (waiters_.load(std::memory_order_seq_cst) != 0) {
    (void)syscall(SYS_futex, word(seq_), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }
}

bool Wakeup::waitFor(std::uint32_t seen, std::int64_t timeout_ns) noexcept {
  if (timeout_ns <= 0) return seq_.load(std::memory_order_seq_cst) != seen;
  bool timed_out = false;
  waiters_.fetch_add(1, std::memory_order_seq_cst);
  if (seq_.load(std::memory_order_seq_cst) == seen) {
    const timespec ts = timespecOf(timeout_ns);
    // The kernel sleeps only if the word still holds `seen` (no lost wake-up); EAGAIN,
    // EINTR and ETIMEDOUT all mean "look again", which the caller does.
    const long r = syscall(SYS_futex, word(seq_), FUTEX_WAIT_PRIVATE, seen, &ts, nullptr, 0);
    timed_out = r != 0 && errno == ETIMEDOUT;
  }
  waiters_.fetch_sub(1, std::memory_order_seq_cst);
  return !timed_out;
}

bool Wakeup::waitUntil(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  if (seq_.load(std::memory_order_seq_cst) != seen) return true;
  // A deadline before the epoch would be an invalid timespec (EINVAL): it has passed anyway.
  if (deadline_ns <= 0 || deadline_ns <= monotonicNowNs()) return false;
  bool timed_out = false;
  waiters_.fetch_add(1, std::memory_order_seq_cst);
  if (seq_.load(std::memory_order_seq_cst) == seen) {
    const timespec ts = timespecOf(deadline_ns);
    // FUTEX_WAIT_BITSET takes an absolute timeout on CLOCK_MONOTONIC (no FUTEX_CLOCK_REALTIME);
    // the same "look again" on EAGAIN and EINTR as waitFor.
    const long r = syscall(SYS_futex, word(seq_), FUTEX_WAIT_BITSET_PRIVATE, seen, &ts, nullptr,
                           FUTEX_BITSET_MATCH_ANY);
    timed_out = r != 0 && errno == ETIMEDOUT;
  }
  waiters_.fetch_sub(1, std::memory_order_seq_cst);
  return !timed_out;
}

std::int64_t monotonicNowNs() noexcept {
  timespec ts{};
  (void)clock_gettime(CLOCK_MONOTONIC, &ts);  // cannot fail with a valid clock id and pointer
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace ssl::auv_homing
