// DepthStuckMonitor: a depth reading that does not move while the controller pushes hard.
#pragma once

#include <cstdint>

namespace ssl::control {

// A pressure sensor legitimately repeats its value in still water at the set-point, so a
// repeated value alone says nothing. What a working sensor cannot do is stay put while the
// thrusters push the vehicle up or down: "stuck" is the reading unchanged (within
// `epsilon_m` of where it was) for `window_s` while the controller's heave demand has stayed
// above `min_demand_fraction` of its limit in the same direction over that same window.
//
// The IMU's vertical acceleration is not used: at homing speeds (a few tenths of m/s reached
// over seconds) the vehicle's vertical acceleration is ~0.05 m/s^2, below what a MEMS
// accelerometer resolves once gravity is removed through an attitude known to a degree
// (1 degree of tilt error is 0.17 m/s^2), and integrating it to a velocity drifts within the
// window. The demand is known exactly. What the rule cannot tell from a stuck sensor is a
// vehicle held in place (on the bottom, snagged, against a surface it pushes into): SAFE is
// the right answer there too.
struct DepthStuckConfig {
  double window_s = 3.0;             // 0: not watched
  double epsilon_m = 0.02;           // a change larger than this is movement
  double min_demand_fraction = 0.5;  // |heave demand| / limit counted as "pushing"
};

class DepthStuckMonitor {
 public:
  DepthStuckMonitor() = default;
  explicit DepthStuckMonitor(const DepthStuckConfig& config) : config_(config) {}

  // One controller step at `now_ns`: whether a fresh depth reading exists (`has_depth`), the
  // latest reading, and the controller's last heave demand as a signed fraction of its limit
  // (+ down). True while the reading is stuck. No reading, or a non-finite one, restarts the
  // watch (a silent sensor is its own failsafe). No allocation.
  bool update(std::int64_t now_ns, bool has_depth, double depth_m, double demand_fraction);

  // Forgets the history (the watch restarts at the next update).
  void reset();

  [[nodiscard]] const DepthStuckConfig& config() const { return config_; }

 private:
  DepthStuckConfig config_;
  bool have_reference_ = false;
  double reference_m_ = 0.0;
  std::int64_t unchanged_since_ns_ = 0;
  int demand_sign_ = 0;  // -1 up, +1 down, 0 not pushing
  std::int64_t pushing_since_ns_ = 0;
};

}  // namespace ssl::control
