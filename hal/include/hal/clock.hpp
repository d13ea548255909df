// Clock: where the loop reads the time (steady in production, manual in tests and lock-step sim).
#pragma once

#include <chrono>
#include <cstdint>

namespace ssl::hal {

// Monotonic time in ns. Only the loop's owner reads a Clock; everything below it receives
// the time as an argument.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::int64_t nowNs() const = 0;
};

// std::chrono::steady_clock, which libstdc++ implements with CLOCK_MONOTONIC on Linux: the
// same time base as SocketCAN, V4L2 and libgpiod timestamps.
class SteadyClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t nowNs() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

// A clock that moves only when told to: tests and the lock-step simulator.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t t0_ns = 0) : t_ns_(t0_ns) {}
  [[nodiscard]] std::int64_t nowNs() const override { return t_ns_; }
  void set(std::int64_t t_ns) { t_ns_ = t_ns; }
  void advance(std::int64_t dt_ns) { t_ns_ += dt_ns; }

 private:
  std::int64_t t_ns_;
};

}  // namespace ssl::hal
