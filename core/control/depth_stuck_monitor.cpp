// DepthStuckMonitor: the reading's band and the demand's direction, each with its start time.
#include "control/depth_stuck_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace ssl::control {

void DepthStuckMonitor::reset() {
  have_reference_ = false;
  demand_sign_ = 0;
}

bool DepthStuckMonitor::update(std::int64_t now_ns, bool has_depth, double depth_m,
                               double demand_fraction) {
  if (!(config_.window_s > 0.0)) return false;
  if (!has_depth || !std::isfinite(depth_m)) {
    reset();
    return false;
  }
  // The reading: a band of +-epsilon around where it was when the band started.
  if (!have_reference_ || std::abs(depth_m - reference_m_) > config_.epsilon_m) {
    have_reference_ = true;
    reference_m_ = depth_m;
    unchanged_since_ns_ = now_ns;
  }
  // The demand: pushing one way, continuously.
  int sign = 0;
  if (std::isfinite(demand_fraction)) {
    if (demand_fraction >= config_.min_demand_fraction) sign = 1;
    if (demand_fraction <= -config_.min_demand_fraction) sign = -1;
  }
  if (sign != demand_sign_) {
    demand_sign_ = sign;
    pushing_since_ns_ = now_ns;
  }
  if (sign == 0) return false;
  const std::int64_t since_ns = std::max(unchanged_since_ns_, pushing_since_ns_);
  return static_cast<double>(now_ns - since_ns) >= config_.window_s * 1e9;
}

}  // namespace ssl::control
