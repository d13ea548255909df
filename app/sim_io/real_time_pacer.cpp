// RealTimePacer: wall-clock pacing of simulated time with bounded catch-up.
#include "sim_io/real_time_pacer.hpp"

#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

namespace ssl::sim_io {
namespace {

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void steadySleepUntil(std::int64_t t_ns) {
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t_ns)));
}

}  // namespace

RealTimePacer::RealTimePacer(double speed, std::int64_t max_lag_ns)
    : RealTimePacer(speed, max_lag_ns, steadyNowNs, steadySleepUntil) {}

RealTimePacer::RealTimePacer(double speed, std::int64_t max_lag_ns, NowFn now,
                             SleepUntilFn sleep_until)
    : speed_(speed > 0.0 && std::isfinite(speed) ? speed : 1.0),
      max_lag_ns_(max_lag_ns),
      now_(std::move(now)),
      sleep_until_(std::move(sleep_until)) {}

void RealTimePacer::start(std::int64_t t_sim_ns) {
  anchor_wall_ns_ = now_();
  anchor_sim_ns_ = t_sim_ns;
}

std::int64_t RealTimePacer::waitUntil(std::int64_t t_sim_ns) {
  ++stats_.waits;
  const auto target_ns =
      anchor_wall_ns_ + std::llround(static_cast<double>(t_sim_ns - anchor_sim_ns_) / speed_);
  const std::int64_t now_ns = now_();
  const std::int64_t lag_ns = now_ns - target_ns;
  if (lag_ns <= 0) {
    sleep_until_(target_ns);
    return 0;
  }
  ++stats_.late;
  if (lag_ns > stats_.max_lag_ns) stats_.max_lag_ns = lag_ns;
  if (lag_ns > max_lag_ns_) {
    ++stats_.re_anchored;
    anchor_wall_ns_ = now_ns;
    anchor_sim_ns_ = t_sim_ns;
  }
  return lag_ns;
}

}  // namespace ssl::sim_io
