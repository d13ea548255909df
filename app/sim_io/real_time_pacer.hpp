// RealTimePacer: runs the lock-step simulation against the wall clock, for the desktop demo.
#pragma once

#include <cstdint>
#include <functional>

namespace ssl::sim_io {

// Ties simulated time to a monotonic clock: start(t_sim) anchors it, then waitUntil(t_sim)
// sleeps until the wall clock reaches anchor + (t_sim - t_sim_at_start) / speed. When the
// caller is late (the simulation, or the renderer, could not keep up) it does not sleep and
// reports how late it was; beyond `max_lag_ns` it gives up on catching up and re-anchors
// (counted), so a stall does not turn into a burst of simulated time.
//
// The clock and the sleep are injectable (tests use a fake clock; the default is
// std::chrono::steady_clock and std::this_thread::sleep_until), so the pacing logic is
// tested without timing.
class RealTimePacer {
 public:
  using NowFn = std::function<std::int64_t()>;             // monotonic ns
  using SleepUntilFn = std::function<void(std::int64_t)>;  // until that monotonic ns

  struct Stats {
    std::uint64_t waits = 0;
    std::uint64_t late = 0;         // waits that found the clock already past the target
    std::uint64_t re_anchored = 0;  // waits later than max_lag_ns
    std::int64_t max_lag_ns = 0;
  };

  explicit RealTimePacer(double speed = 1.0, std::int64_t max_lag_ns = 200'000'000);
  RealTimePacer(double speed, std::int64_t max_lag_ns, NowFn now, SleepUntilFn sleep_until);

  void start(std::int64_t t_sim_ns);
  // Returns the lag (ns) found: 0 when on time (it slept), > 0 when late.
  std::int64_t waitUntil(std::int64_t t_sim_ns);
  [[nodiscard]] const Stats& stats() const { return stats_; }
  [[nodiscard]] double speed() const { return speed_; }

 private:
  double speed_;
  std::int64_t max_lag_ns_;
  NowFn now_;
  SleepUntilFn sleep_until_;
  std::int64_t anchor_wall_ns_ = 0;
  std::int64_t anchor_sim_ns_ = 0;
  Stats stats_;
};

}  // namespace ssl::sim_io
