// HelperPool: work claimed with one compare-and-swap, wake-ups on futexes.
#include "helper_pool.hpp"

#include <chrono>

namespace ssl::auv_homing {
namespace {

constexpr std::uint64_t kIndexMask = 0xFFFF;

// Whether the job in work word `w` has an item nobody has claimed.
constexpr bool itemsLeft(std::uint64_t w) { return (w & kIndexMask) < ((w >> 16) & kIndexMask); }
constexpr std::int64_t kHelperSleepNs = 1'000'000;  // a helper looks at `stop` every 1 ms
// The caller waits for the items helpers took in slices, so that a lost wake-up (there is
// none by design) would cost a slice, not the frame.
constexpr std::int64_t kCallerSliceNs = 100'000;
// After prepare(), how long a helper polls for the job before it sleeps again: longer than
// a full frame's load and noise estimate (~0.2 ms), short enough that a prepare() with no
// job after it (an error on the way) costs little.
constexpr auto kPollFor = std::chrono::milliseconds(1);

// A spin-wait hint: lets the sibling hardware thread run, saves power.
inline void cpuRelax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield");
#endif
}

}  // namespace

int HelperPool::claim() noexcept {
  std::uint64_t w = work_.load(std::memory_order_acquire);
  for (;;) {
    if (!itemsLeft(w)) return -1;
    // Acquire on success: the job's fn_, ctx_ (written before work_ was published) are seen.
    if (work_.compare_exchange_weak(w, w + 1, std::memory_order_acq_rel,
                                    std::memory_order_acquire)) {
      return static_cast<int>(w & kIndexMask);
    }
  }
}

int HelperPool::drain() noexcept {
  int ran = 0;
  for (int i = claim(); i >= 0; i = claim()) {
    // fn_, ctx_ and size_ cannot change before this item is counted done (run() waits for
    // it), so they are read before that, not after.
    const int size = size_;
    fn_(ctx_, i);
    ++ran;
    // Release: the item's writes are seen by the caller that reads done_ == size.
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == size) done_wake_.notify();
  }
  return ran;
}

void HelperPool::run(int n, Task fn, void* ctx) noexcept {
  if (n <= 0) return;
  if (serving() == 0) {
    for (int i = 0; i < n; ++i) fn(ctx, i);
    return;
  }
  // The previous job is over (every item counted done), so no helper reads these now.
  fn_ = fn;
  ctx_ = ctx;
  size_ = n;
  done_.store(0, std::memory_order_relaxed);
  ++generation_;
  work_.store(static_cast<std::uint64_t>(generation_) << 32 | static_cast<std::uint64_t>(n) << 16,
              std::memory_order_release);
  job_wake_.notify();
  (void)drain();
  while (done_.load(std::memory_order_acquire) != n) {
    const std::uint32_t seen = done_wake_.value();
    if (done_.load(std::memory_order_acquire) == n) break;
    (void)done_wake_.waitFor(seen, kCallerSliceNs);
  }
}

void HelperPool::prepare() noexcept {
  if (serving() > 0) job_wake_.notify();
}

void HelperPool::serve(const std::atomic<bool>& stop) noexcept {
  serving_.fetch_add(1, std::memory_order_relaxed);
  std::uint32_t last_wake = job_wake_.value();
  while (!stop.load(std::memory_order_relaxed)) {
    const std::uint32_t seen = job_wake_.value();
    int ran = drain();
    if (ran == 0 && seen != last_wake) {
      // Woken (prepare() or run()) and nothing to claim yet: the job is on its way.
      const auto until = std::chrono::steady_clock::now() + kPollFor;
      std::uint64_t w = work_.load(std::memory_order_relaxed);
      while (!itemsLeft(w) && std::chrono::steady_clock::now() < until &&
             !stop.load(std::memory_order_relaxed)) {
        cpuRelax();
        w = work_.load(std::memory_order_relaxed);
      }
      ran = drain();
    }
    last_wake = seen;
    if (ran > 0) {
      helped_.fetch_add(static_cast<std::uint64_t>(ran), std::memory_order_relaxed);
    } else {
      (void)job_wake_.waitFor(seen, kHelperSleepNs);
    }
  }
  serving_.fetch_sub(1, std::memory_order_relaxed);
}

}  // namespace ssl::auv_homing
