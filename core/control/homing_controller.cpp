// HomingController: state transitions, the control law of each state, allocation.
#include "control/homing_controller.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "control/angle.hpp"

namespace ssl::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The line-of-sight rate fed forward to the yaw PID: low-pass time constant (a few tracker
// updates: the bearing carries the detector's and the IMU's noise) and bound.
constexpr double kLosRateFilterS = 0.3;
constexpr double kMaxLosRateRadS = 0.5;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// The axis law's weight ramps at most this fast (per s): the sway loop's measurement moves
// from the target's offset (~0 while the yaw centres it) to the axis's, which may be metres,
// and its derivative must not see a step.
constexpr double kAxisWeightRatePerS = 0.5;
// The axis law weighs nothing below kAxisViewOffRad of viewing angle, fully from
// kAxisViewFullRad (see lateralOffset()).
constexpr double kAxisViewOffRad = 5.0 * std::numbers::pi / 180.0;
constexpr double kAxisViewFullRad = 10.0 * std::numbers::pi / 180.0;
// The board's heading is learnt within this range only: nearer, the normal is better (scenario
// C: 1.4-2.2 degrees median error within 1.5 m against 8-13 degrees at 1.5-2.5 m).
constexpr double kBoardLearnRangeM = 1.5;
// The face is used only while its printed side looks at the vehicle within this angle (the
// tracker sees no pattern beyond ~70 degrees) and it stands within this of vertical.
constexpr double kMaxViewAngleRad = 75.0 * std::numbers::pi / 180.0;
constexpr double kMinHorizontalNormal = 0.7;
// The board's heading and the along-board force are low-pass filtered over this (s): the
// tracker's normal is noisy, and the moored target sways by a few degrees.
constexpr double kBoardFilterS = 1.0;
// Docking off the axis (dockHoldRange()): the range held per metre of axis offset, the band
// above it that counts as waiting, and the most waiting per approach.
constexpr double kDockRangePerAxisOffset = 2.0;
constexpr double kAxisWaitBandM = 0.3;
// The axis integral acts within this of the axis or while the offset is not shrinking:
// integrating while the sway swung the vehicle round onto the axis from 30 degrees off, it
// wound up and the unit plant overshot the axis by 24 degrees.
constexpr double kAxisIntegralZoneM = 0.1;
constexpr double kAxisSettledRateMS = 0.02;
constexpr double kMaxAxisWaitS = 20.0;

}  // namespace

const char* stateName(HomingState state) {
  switch (state) {
    case HomingState::kSearch:
      return "SEARCH";
    case HomingState::kAlign:
      return "ALIGN";
    case HomingState::kHome:
      return "HOME";
    case HomingState::kDocked:
      return "DOCKED";
    case HomingState::kLost:
      return "LOST";
    case HomingState::kSafe:
      return "SAFE";
  }
  return "?";
}

void HomingController::setTunable(TunableParam p, double value) {
  control::setTunable(config_, p, value);
  yaw_pid_.retune(config_.yaw_pid);
  depth_pid_.retune(config_.depth_pid);
  surge_pid_.retune(config_.surge_pid);
  sway_pid_.retune(config_.sway_pid);
}

Result<HomingController> HomingController::create(const ControllerConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  Result<ThrusterAllocator> alloc = ThrusterAllocator::create(config.allocation);
  if (!alloc.ok()) return alloc.error();
  return HomingController(config, *alloc);
}

HomingController::HomingController(const ControllerConfig& config,
                                   const ThrusterAllocator& allocator)
    : config_(config),
      allocator_(allocator),
      failsafe_(config.failsafe),
      yaw_pid_(config.yaw_pid),
      depth_pid_(config.depth_pid),
      surge_pid_(config.surge_pid),
      sway_pid_(config.sway_pid),
      observer_(config.current) {}

void HomingController::reset() {
  state_ = HomingState::kSearch;
  started_ = false;
  depth_index_ = 0;
  heave_demand_fraction_ = 0.0;
  resetPids();
  observer_.reset();
  observed_ = false;
  last_achieved_.setZero();
  hold_valid_ = false;
}

void HomingController::resetPids() {
  yaw_pid_.reset();
  depth_pid_.reset();
  surge_pid_.reset();
  sway_pid_.reset();
}

void HomingController::enter(HomingState s, std::int64_t now_ns, double yaw_rad) {
  state_ = s;
  state_since_ns_ = now_ns;
  switch (s) {
    case HomingState::kSearch:
      // Spin from where the vehicle points; the depth list continues where it was.
      yaw_demand_rad_ = yaw_rad;
      turned_rad_ = 0.0;
      last_yaw_rad_ = yaw_rad;
      depth_step_ns_ = now_ns;
      // The square starts here: the target was last seen near here, or never.
      transit_ = false;
      stop_turned_rad_ = 0.0;
      leg_index_ = 0;
      hold_valid_ = false;  // the position held is where the search starts
      surge_pid_.reset();
      sway_pid_.reset();
      break;
    case HomingState::kAlign:
      aligned_ = false;
      unseen_ = false;
      surge_pid_.reset();
      sway_pid_.reset();
      break;
    case HomingState::kHome:
      blind_ = false;
      unseen_ = false;
      closing_valid_ = false;
      closing_speed_m_s_ = 0.0;
      current_sway_n_ = 0.0;
      surge_cap_n_ = std::numeric_limits<double>::infinity();
      speed_integral_n_ = std::numeric_limits<double>::infinity();
      last_surge_n_ = 0.0;
      closest_range_m_ = std::numeric_limits<double>::infinity();
      axis_weight_ = 0.0;
      axis_integral_n_ = 0.0;
      last_axis_lateral_m_ = 0.0;
      axis_wait_s_ = 0.0;
      axis_rate_m_s_ = 0.0;
      board_valid_ = false;
      surge_pid_.reset();
      sway_pid_.reset();
      break;
    case HomingState::kLost:
      lost_since_ns_ = now_ns;  // yaw and depth demands are held as they are
      backoff_until_ns_ = now_ns;
      break;
    case HomingState::kDocked:
      contact_ns_ = now_ns;
      break;
    case HomingState::kSafe:
      resetPids();
      break;
  }
}

double HomingController::clampDepth(double depth_m) const {
  return std::clamp(depth_m, config_.depth.min_depth_m, config_.depth.max_depth_m);
}

HomingController::TargetView HomingController::viewOf(const ControllerInputs& in) const {
  const ControllerConfig& c = config_;
  // The target in the level frame (heading-aligned, horizontal): x_level = Ry(pitch) Rx(roll)
  // x_vehicle for ZYX Euler angles.
  const TargetEstimate& t = in.target;
  TargetView v;
  v.seen = t.status == TrackStatus::kTracking && t.confidence >= c.target.min_confidence &&
           seconds(in.now_ns - t.t_ns) <= c.target.max_age_s && t.p_vehicle_target_m.allFinite();
  if (v.seen) {
    const Eigen::Vector3d p =
        Eigen::AngleAxisd(in.attitude.pitch_rad, Eigen::Vector3d::UnitY()) *
        (Eigen::AngleAxisd(in.attitude.roll_rad, Eigen::Vector3d::UnitX()) * t.p_vehicle_target_m);
    v.bearing_rad = std::atan2(p.y(), p.x());
    v.range_m = std::hypot(p.x(), p.y());
    v.target_depth_m = in.depth_m + p.z();
    v.seen = std::isfinite(v.bearing_rad) && std::isfinite(v.target_depth_m);
    axisOf(in, p, v);
  }
  if (!v.seen) {
    v.bearing_rad = 0.0;
    v.range_m = 0.0;
    v.target_depth_m = 0.0;
  }
  v.lateral_m = v.range_m * std::sin(v.bearing_rad);
  v.t_ns = t.t_ns;
  return v;
}

void HomingController::axisOf(const ControllerInputs& in, const Eigen::Vector3d& p_level,
                              TargetView& v) {
  const TargetEstimate& t = in.target;
  if (!std::isfinite(t.normal_sigma_rad) || !t.n_vehicle_face.allFinite()) return;
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(in.attitude.pitch_rad, Eigen::Vector3d::UnitY()) *
      (Eigen::AngleAxisd(in.attitude.roll_rad, Eigen::Vector3d::UnitX()) * t.n_vehicle_face);
  const Eigen::Vector2d n_h(n.x(), n.y());
  const Eigen::Vector2d to_vehicle(-p_level.x(), -p_level.y());
  const double range = to_vehicle.norm();
  if (!(n_h.norm() >= kMinHorizontalNormal) || !(range > 0.0)) return;
  const Eigen::Vector2d u = n_h.normalized();
  if (!(u.dot(to_vehicle) >= std::cos(kMaxViewAngleRad) * range)) return;
  // The vehicle relative to the target is along the axis (u) plus across it (w, u turned a
  // quarter to the right in the x-forward y-right frame); the foot of the perpendicular is
  // -(to_vehicle . w) w away. Facing the printed side, w points along the vehicle's -y, so
  // the offset to the axis along the vehicle's y is (to_vehicle . w).
  const Eigen::Vector2d w(-u.y(), u.x());
  v.face_valid = true;
  v.axis_lateral_m = to_vehicle.dot(w);
  v.face_bearing_rad = std::atan2(-u.y(), -u.x());
  v.face_sigma_rad = t.normal_sigma_rad;
  v.view_angle_rad = std::atan2(std::abs(v.axis_lateral_m), u.dot(to_vehicle));
}

// ---- Transitions ----------------------------------------------------------------------------

void HomingController::leaveSearch(const TargetView& v, std::int64_t now_ns, double yaw_rad) {
  if (v.seen) {
    enter(HomingState::kAlign, now_ns, yaw_rad);
  } else if (config_.search.give_up_s > 0.0 &&
             seconds(now_ns - state_since_ns_) >= config_.search.give_up_s) {
    failsafe_.abort();  // SAFE from the next step, latched
  }
}

bool HomingController::graceOver(bool seen, std::int64_t now_ns) {
  if (seen) {
    unseen_ = false;
    return false;
  }
  if (!unseen_) {
    unseen_ = true;
    unseen_since_ns_ = now_ns;
  }
  return seconds(now_ns - unseen_since_ns_) >= config_.target.lost_grace_s;
}

void HomingController::leaveAlign(const TargetView& v, std::int64_t now_ns, double yaw_rad) {
  const bool gone = graceOver(v.seen, now_ns);
  if (!v.seen) {
    if (gone) enter(HomingState::kLost, now_ns, yaw_rad);
  } else if (std::abs(v.bearing_rad) <= config_.align.tolerance_rad) {
    if (!aligned_) {
      aligned_ = true;
      aligned_since_ns_ = now_ns;
    }
    if (seconds(now_ns - aligned_since_ns_) >= config_.align.dwell_s) {
      enter(HomingState::kHome, now_ns, yaw_rad);
    }
  } else {
    aligned_ = false;
  }
}

void HomingController::leaveHome(const TargetView& v, const ControllerInputs& in, double yaw_rad) {
  const ControllerConfig& c = config_;
  const std::int64_t now = in.now_ns;
  if (in.collision_adc > c.docked.collision_threshold_adc) {
    enter(HomingState::kDocked, now, yaw_rad);
  } else if (!v.seen) {
    // Docking: the camera loses the target at close range; keep going blind a while.
    // Once this approach has been inside the blind range, a last estimate farther out
    // does not cancel it: near the board a lone pattern, half out of the view, can put
    // the estimate back out (scenario D: 1.18 m after 1.03 m, then lost -> LOST).
    const bool dock = c.home.standoff_m == 0.0;
    const bool may_go_blind = dock && closest_range_m_ <= c.home.dock_blind_range_m;
    if (may_go_blind && !blind_) {
      blind_ = true;
      blind_since_ns_ = now;
    }
    const bool gone = graceOver(false, now);
    if (may_go_blind ? seconds(now - blind_since_ns_) > c.home.dock_blind_timeout_s : gone) {
      enter(HomingState::kLost, now, yaw_rad);
    }
  } else {
    blind_ = false;
    graceOver(true, now);
  }
}

void HomingController::leaveDocked(const ControllerInputs& in, double yaw_rad) {
  const DockedConfig& d = config_.docked;
  if (d.action != DockedAction::kPress) return;  // the other actions stay until reset()
  if (in.collision_adc > d.collision_threshold_adc) {
    contact_ns_ = in.now_ns;
  } else if (seconds(in.now_ns - contact_ns_) > d.contact_loss_s) {
    // Pushed off (a gust, the target moved): back off to see the target again, then LOST
    // re-acquires it and HOME docks again.
    enter(HomingState::kLost, in.now_ns, yaw_rad);
    backoff_until_ns_ = in.now_ns + static_cast<std::int64_t>(std::llround(d.backoff_s * 1e9));
  }
}

void HomingController::leaveLost(const TargetView& v, std::int64_t now_ns, double yaw_rad) {
  if (v.seen) {
    enter(HomingState::kAlign, now_ns, yaw_rad);
  } else if (seconds(now_ns - lost_since_ns_) >= config_.lost.timeout_s) {
    enter(HomingState::kSearch, now_ns, yaw_rad);
  }
}

// ---- Control laws ---------------------------------------------------------------------------

HomingController::StateDemand HomingController::runSearch(std::int64_t now_ns, double yaw_rad,
                                                          double dt_s) {
  const SearchConfig& s = config_.search;
  if (transit_) {
    if (now_ns < leg_until_ns_) {
      // On the leg's heading, driving once roughly on it (as HOME gates its surge).
      yaw_demand_rad_ = leg_heading_rad_;
      const double error = wrapPi(leg_heading_rad_ - yaw_rad);
      StateDemand d;
      if (std::isfinite(error) && std::abs(error) < config_.home.max_bearing_for_surge_rad) {
        d.surge_n = s.transit_surge_n * std::cos(error);
      }
      if (s.hold_position && config_.current.enabled && observer_.hasPosition()) {
        // Over the ground: the leg's heading at the still-water speed of its force, the
        // current's drag cancelled; the corner's spin holds where the leg ends.
        const double speed = observer_.surgeSpeedFor(d.surge_n);
        const Eigen::Vector2d f = forceForGroundVelocity(
            speed * Eigen::Vector2d(std::cos(leg_heading_rad_), std::sin(leg_heading_rad_)),
            yaw_rad);
        d.surge_n = f.x();
        d.sway_n = f.y();
        hold_valid_ = false;
      }
      depth_demand_m_ = s.depths_m[depth_index_];
      return d;
    }
    // The corner: spin again from here.
    transit_ = false;
    stop_turned_rad_ = 0.0;
    if (std::isfinite(yaw_rad)) {
      yaw_demand_rad_ = yaw_rad;
      last_yaw_rad_ = yaw_rad;
    }
  }
  double lead = wrapPi(yaw_demand_rad_ + s.yaw_rate_rad_s * dt_s - yaw_rad);
  lead = std::clamp(lead, -s.max_yaw_lead_rad, s.max_yaw_lead_rad);
  if (std::isfinite(yaw_rad)) {
    yaw_demand_rad_ = wrapPi(yaw_rad + lead);
    const double turned = wrapPi(yaw_rad - last_yaw_rad_);
    turned_rad_ += turned;
    stop_turned_rad_ += turned;
    last_yaw_rad_ = yaw_rad;
  }
  if (s.pattern == SearchPattern::kExpandingSquare && leg_index_ < s.max_legs &&
      std::abs(stop_turned_rad_) >= kTwoPi * s.spins_per_stop && std::isfinite(yaw_rad)) {
    // Legs 1, 1, 2, 2, 3, 3 ... x leg_s, each 90 degrees on from the last in the spin's
    // direction; the first on the heading where the spin ended.
    const double turn = std::copysign(kTwoPi / 4.0, s.yaw_rate_rad_s);
    leg_heading_rad_ = leg_index_ == 0 ? yaw_rad : wrapPi(leg_heading_rad_ + turn);
    const double leg_s = s.leg_s * static_cast<double>(leg_index_ / 2 + 1);
    leg_until_ns_ = now_ns + static_cast<std::int64_t>(std::llround(leg_s * 1e9));
    ++leg_index_;
    transit_ = true;
  }
  bool next_depth = false;
  if (s.depth_step == DepthStep::kFullTurn) {
    if (std::abs(turned_rad_) >= kTwoPi) {
      next_depth = true;
      turned_rad_ -= std::copysign(kTwoPi, turned_rad_);
    }
  } else if (seconds(now_ns - depth_step_ns_) >= s.step_period_s) {
    next_depth = true;
    depth_step_ns_ = now_ns;
  }
  if (next_depth) {
    depth_index_ = static_cast<std::uint32_t>((depth_index_ + 1) % s.depths_m.size());
  }
  depth_demand_m_ = s.depths_m[depth_index_];
  StateDemand d;
  const Eigen::Vector2d hold = searchHoldForce(yaw_rad);
  d.surge_n = hold.x();
  d.sway_n = hold.y();
  return d;
}

HomingController::StateDemand HomingController::runAlign(const TargetView& v, double yaw_rad) {
  if (!v.seen) return {};  // within the grace: the demands held, as LOST would
  yaw_demand_rad_ = wrapPi(yaw_rad + v.bearing_rad);
  if (config_.home.track_target_depth) {
    depth_demand_m_ = clampDepth(v.target_depth_m + config_.home.depth_offset_m);
  }
  return {};
}

HomingController::StateDemand HomingController::runHome(const TargetView& v, double yaw_rad,
                                                        double dt_s) {
  const HomeConfig& h = config_.home;
  const bool dock = h.standoff_m == 0.0;
  StateDemand d;
  if (v.seen) {
    yaw_demand_rad_ = wrapPi(yaw_rad + v.bearing_rad);
    if (h.track_target_depth) depth_demand_m_ = clampDepth(v.target_depth_m + h.depth_offset_m);
    // Range error as "-range towards -standoff": the PID's derivative acts on the range
    // rate (braking while closing in) and its limits apply to the surge force as is.
    // Docking off the target's axis, the range to close to is held while the sway brings
    // the vehicle onto it (dockHoldRange()), without the minimum approach force.
    const double hold_m = dock ? dockHoldRange(v, dt_s) : h.standoff_m;
    const bool waiting = dock && hold_m > 0.0 && v.range_m < hold_m + kAxisWaitBandM;
    const double pid = surge_pid_.update(-hold_m, -v.range_m, dt_s);
    const double gate =
        std::abs(v.bearing_rad) < h.max_bearing_for_surge_rad ? std::cos(v.bearing_rad) : 0.0;
    d.surge_n = gate * (dock && !waiting ? std::max(pid, h.dock_min_surge_n) : pid);
    if (dock) d.surge_n = governSurge(v, d.surge_n, dt_s);
    d.sway_n = sway_pid_.update(0.0, -lateralOffset(v, dt_s), dt_s) + axis_integral_n_;
    if (dock && v.range_m <= h.dock_final_range_m && los_valid_) {
      // The last stretch: pointed at the target and slowed, the line of sight turns only when
      // something carries the vehicle across it, -range x rate m/s (> 0: to the right): a
      // cross current. The sway force that stops it is learnt (integrated) and kept blind
      // and while DOCKED, where the camera sees nothing.
      current_sway_n_ = std::clamp(
          current_sway_n_ + h.dock_current_gain_n_per_m * v.range_m * los_rate_rad_s_ * dt_s,
          config_.sway_pid.output_min, config_.sway_pid.output_max);
    }
    d.sway_n = std::clamp(d.sway_n + current_sway_n_, config_.sway_pid.output_min,
                          config_.sway_pid.output_max);
    closest_range_m_ = std::min(closest_range_m_, v.range_m);
    last_surge_n_ = d.surge_n;
    if (dock) learnBoard(v, yaw_rad, dt_s);
  } else if (blind_) {
    // Dead reckoning of the last half metre: the depth demand held; the line of sight
    // keeps turning at its last rate (in a cross current the vehicle was turning to keep
    // pointing at the target, and stopping that turn at the blind range let the current
    // set the nose 0.1 m off the centre: scenario D); the last surge and sway forces,
    // which were what held the vehicle against the current (crabbing and swaying) when
    // the target was last seen.
    yaw_demand_rad_ = wrapPi(yaw_demand_rad_ + los_rate_rad_s_ * dt_s);
    d.surge_n = std::max(h.dock_min_surge_n, last_surge_n_);
    if (std::isfinite(surge_cap_n_)) {
      // Governed: the cap as last seen, but never less than the press force, so a cap that
      // was braking at the last sighting cannot back the vehicle away from a board it no
      // longer sees.
      d.surge_n = std::max(std::min(d.surge_n, surge_cap_n_), config_.docked.press_surge_n);
    }
    d.sway_n = std::clamp(sway_pid_.output() + current_sway_n_, config_.sway_pid.output_min,
                          config_.sway_pid.output_max);
    if (h.dock_blind_use_current) steerBlindWithCurrent(yaw_rad, &d);
  }
  return d;
}

// Docking off the axis: a range of kDockRangePerAxisOffset times the axis offset (a viewing
// angle within ~27 degrees), so that the approach reaches the axis before the board and
// arrives square (straight in from 30 degrees off, the unit plant touched 20 degrees off
// square); 0 once on the axis, without a usable normal, or after kMaxAxisWaitS of waiting
// in this approach (a current the sway cannot beat must not keep the vehicle off the board).
double HomingController::dockHoldRange(const TargetView& v, double dt_s) {
  if (axis_weight_ <= 0.0 || !v.face_valid || axis_wait_s_ >= kMaxAxisWaitS) return 0.0;
  const double hold = axis_weight_ * kDockRangePerAxisOffset * std::abs(last_axis_lateral_m_);
  if (v.range_m < hold + kAxisWaitBandM) axis_wait_s_ += dt_s;
  return hold;
}

double HomingController::lateralOffset(const TargetView& v, double dt_s) {
  const HomeConfig& h = config_.home;
  // Full weight at half the gate's sigma, none at the gate.
  // And none near the axis: seen nearly face-on, the tilt of a planar target is ambiguous
  // (the mirrored tilt reprojects almost as well), and the tracker settles on either with a
  // sigma of ~2 degrees: on scenario C its normal was 8-13 degrees off (median, 1.5-2.5 m)
  // with the vehicle ~6 degrees off the axis, twice the viewing angle. Steering by it there
  // pushed the vehicle the wrong way; the axis law brings the view within kAxisViewFullRad
  // and the target's offset holds it from there.
  double target = 0.0;
  const bool axis_here = h.standoff_m > 0.0 || h.axis_in_dock;
  if (h.axis_sigma_rad > 0.0 && v.face_valid && axis_here) {
    target = std::clamp(2.0 - 2.0 * v.face_sigma_rad / h.axis_sigma_rad, 0.0, 1.0) *
             std::clamp((v.view_angle_rad - kAxisViewOffRad) / (kAxisViewFullRad - kAxisViewOffRad),
                        0.0, 1.0);
  }
  const double step = kAxisWeightRatePerS * dt_s;
  axis_weight_ = std::clamp(target, axis_weight_ - step, axis_weight_ + step);
  // The offset's rate, filtered (the normal is noisy): the integral acts near the axis, or
  // where the offset is not shrinking (a current holds the vehicle off), not while the sway
  // is bringing the vehicle round onto the axis.
  if (v.face_valid && dt_s > 0.0) {
    const double raw = (v.axis_lateral_m - last_axis_lateral_m_) / dt_s;
    if (axis_weight_ > 0.0 && std::isfinite(raw)) {
      axis_rate_m_s_ += dt_s / (kBoardFilterS + dt_s) * (raw - axis_rate_m_s_);
    }
  }
  const bool near = std::abs(v.axis_lateral_m) <= kAxisIntegralZoneM;
  const double shrinking_m_s = -std::copysign(1.0, v.axis_lateral_m) * axis_rate_m_s_;
  if (axis_weight_ >= 1.0 && (near || shrinking_m_s < kAxisSettledRateMS)) {
    axis_integral_n_ = std::clamp(axis_integral_n_ + h.axis_ki_n_per_m_s * v.axis_lateral_m * dt_s,
                                  config_.sway_pid.output_min, config_.sway_pid.output_max);
  }
  // While the weight ramps down on a face no longer usable, the last offset stands in.
  if (v.face_valid) last_axis_lateral_m_ = v.axis_lateral_m;
  return axis_weight_ * last_axis_lateral_m_ + (1.0 - axis_weight_) * v.lateral_m;
}

// What DOCKED keeps of the approach: the board's heading, from the last steps where the
// normal was sure and near enough to be good.
void HomingController::learnBoard(const TargetView& v, double yaw_rad, double dt_s) {
  const HomeConfig& h = config_.home;
  if (!v.face_valid || h.axis_sigma_rad <= 0.0 || v.face_sigma_rad > 0.5 * h.axis_sigma_rad ||
      !std::isfinite(yaw_rad)) {
    return;
  }
  if (v.range_m > kBoardLearnRangeM) return;
  const double a = dt_s / (kBoardFilterS + dt_s);
  const double board_yaw = wrapPi(yaw_rad + v.face_bearing_rad);
  if (!board_valid_) {
    board_valid_ = true;
    board_yaw_rad_ = board_yaw;
  } else {
    board_yaw_rad_ = wrapPi(board_yaw_rad_ + a * wrapPi(board_yaw - board_yaw_rad_));
  }
}

double HomingController::governSurge(const TargetView& v, double surge_n, double dt_s) {
  constexpr double kClosingFilterS = 0.5;  // a few tracker updates: the range is noisy
  const HomeConfig& h = config_.home;
  if (!closing_valid_) {
    closing_valid_ = true;
    closing_range_m_ = v.range_m;
    closing_t_ns_ = v.t_ns;
  } else if (v.t_ns > closing_t_ns_) {
    const double dt_e = seconds(v.t_ns - closing_t_ns_);
    const double raw = (closing_range_m_ - v.range_m) / dt_e;
    if (std::isfinite(raw)) {
      closing_speed_m_s_ += dt_e / (kClosingFilterS + dt_e) * (raw - closing_speed_m_s_);
    }
    closing_range_m_ = v.range_m;
    closing_t_ns_ = v.t_ns;
  }
  if (h.dock_contact_speed_m_s <= 0.0 || v.range_m > h.dock_final_range_m) return surge_n;
  // A PI law on the speed error: the integral starts from the force of the moment
  // (bumpless) and its time constant, kIntegralS, is a few times the vehicle's speed
  // response (an integral alone, tried first, oscillated: braking at -2.4 N to 0.1 m/s,
  // then 7.2 N again into the blind stretch, touching at 0.35 m/s in scenario C). Negative
  // values brake: the vehicle's momentum outlasts a cut in thrust.
  constexpr double kIntegralS = 4.0;
  const double lo = config_.surge_pid.output_min;
  const double hi = config_.surge_pid.output_max;
  const double error = h.dock_contact_speed_m_s - closing_speed_m_s_;
  if (!std::isfinite(speed_integral_n_)) speed_integral_n_ = surge_n;
  speed_integral_n_ =
      std::clamp(speed_integral_n_ + h.dock_speed_gain_n_per_m / kIntegralS * error * dt_s, lo, hi);
  surge_cap_n_ = std::clamp(speed_integral_n_ + h.dock_speed_gain_n_per_m * error, lo, hi);
  return std::min(surge_n, surge_cap_n_);
}

HomingController::StateDemand HomingController::pressSquare(double yaw_rad) {
  const DockedConfig& c = config_.docked;
  StateDemand d;
  yaw_demand_rad_ = board_yaw_rad_;
  // The board's inward normal and the along-board direction (its quarter turn to the right)
  // in the body frame; the demand is the press along the one and the learnt force along the
  // other, whatever the heading error of the moment.
  const double delta = std::isfinite(yaw_rad) ? wrapPi(board_yaw_rad_ - yaw_rad) : 0.0;
  // The steady force the approach learnt against a current (the axis integral and the line
  // of sight's drift); not the demand of the last steps, whose transients (the sway still
  // bringing the vehicle onto the axis) slid the unit plant's nose 0.8 m in still water.
  const double along = axis_integral_n_ + current_sway_n_;
  d.surge_n = c.press_surge_n * std::cos(delta) - along * std::sin(delta);
  d.sway_n = std::clamp(c.press_surge_n * std::sin(delta) + along * std::cos(delta),
                        config_.sway_pid.output_min, config_.sway_pid.output_max);
  return d;
}

HomingController::StateDemand HomingController::runDocked(double time_in_state_s, double yaw_rad) {
  const DockedConfig& c = config_.docked;
  StateDemand d;
  switch (c.action) {
    case DockedAction::kPress:
      if (c.square_to_board && board_valid_) return pressSquare(yaw_rad);
      // Heading and depth demands held as they were at contact; sway only the current's
      // force learnt in the last stretch: the camera sees nothing this close, and the sway
      // PID's last output, held, pushed the nose along the board (scenario C in still water:
      // 0.13 m in 10 s). Against a 0.2 m/s cross current this does not hold (see
      // docs/architecture.md, Controller: a dock that holds).
      d.surge_n = c.press_surge_n;
      d.sway_n = current_sway_n_;
      break;
    case DockedAction::kStop:
      d.thrusters_off = true;
      break;
    case DockedAction::kHold:
      break;
    case DockedAction::kBackOff:
      if (time_in_state_s < c.backoff_s) d.surge_n = -c.backoff_surge_n;
      break;
  }
  return d;
}

HomingController::StateDemand HomingController::runLost(std::int64_t now_ns, double yaw_rad) {
  // Reverse first after a lost dock; then, with a dead-reckoned target, steer back to it;
  // without one hold the yaw and depth demands, no surge or sway (a current carries the
  // vehicle away: 14 m downstream in 0.35 m/s, issue 16).
  StateDemand d;
  if (now_ns < backoff_until_ns_) {
    d.surge_n = -config_.docked.backoff_surge_n;
    return d;
  }
  // Only with a settled current: before it, the position is dead-reckoned with a current of
  // 0 and its error grows with the real one (measured: 3.7 m after 7 s in 0.25 m/s, on a
  // target seen a few times before it was lost), so holding is the better guess.
  const LostConfig& l = config_.lost;
  if (!config_.current.enabled || !observer_.hasPosition() ||
      observer_.positionSigma() > l.max_position_sigma_m || l.return_speed_m_s <= 0.0 ||
      !observer_.currentUsable() || !std::isfinite(yaw_rad)) {
    return d;
  }
  const Eigen::Vector2d to = observer_.targetFromVehicle();
  const double range = to.norm();
  if (!(range > 1e-3)) return d;
  // Heading at the target (the camera must see it to leave LOST); over the ground towards
  // the return range along the line to it, once roughly pointed at it (as HOME gates its
  // surge); meanwhile only the current's drag cancelled, which holds the vehicle where it is.
  yaw_demand_rad_ = std::atan2(to.y(), to.x());
  const double error = wrapPi(yaw_demand_rad_ - yaw_rad);
  double speed = std::clamp(l.return_gain_per_s * (range - l.return_range_m), -l.return_speed_m_s,
                            l.return_speed_m_s);
  speed = std::abs(error) < config_.home.max_bearing_for_surge_rad ? speed * std::cos(error) : 0.0;
  const Eigen::Vector2d f = forceForGroundVelocity(to / range * speed, yaw_rad);
  d.surge_n = f.x();
  d.sway_n = f.y();
  return d;
}

void HomingController::steerBlindWithCurrent(double yaw_rad, StateDemand* d) {
  // The dead-reckoned target instead of the line of sight's last rate, and the sway that
  // makes the ground track run along the line to it at the closing speed (the current's
  // cross component cancelled) instead of the learnt force.
  if (!config_.current.enabled || !observer_.hasPosition() || !observer_.currentUsable() ||
      !std::isfinite(yaw_rad)) {
    return;
  }
  const Eigen::Vector2d to = observer_.targetFromVehicle();
  const double range = to.norm();
  if (!(range > 1e-3)) return;
  yaw_demand_rad_ = std::atan2(to.y(), to.x());
  d->sway_n = forceForGroundVelocity(to / range * std::max(closing_speed_m_s_, 0.0), yaw_rad).y();
}

Eigen::Vector2d HomingController::forceForGroundVelocity(const Eigen::Vector2d& v_ground_world,
                                                         double yaw_rad) const {
  // Through the water at v_ground - current, turned into the body frame; the force is the
  // model's drag at that velocity (its steady state): the current's share of it is the
  // feed-forward that makes the vehicle crab into the current.
  const Eigen::Vector2d v_r_world = v_ground_world - observer_.usableCurrent();
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  const Eigen::Vector2d v_r_body(c * v_r_world.x() + s * v_r_world.y(),
                                 -s * v_r_world.x() + c * v_r_world.y());
  Eigen::Vector2d f = observer_.dragForce(v_r_body);
  if (!f.allFinite()) return Eigen::Vector2d::Zero();
  f.x() = std::clamp(f.x(), config_.surge_pid.output_min, config_.surge_pid.output_max);
  f.y() = std::clamp(f.y(), config_.sway_pid.output_min, config_.sway_pid.output_max);
  return f;
}

Eigen::Vector2d HomingController::searchHoldForce(double yaw_rad) {
  const SearchConfig& s = config_.search;
  if (!s.hold_position || !config_.current.enabled || !observer_.hasPosition() ||
      !std::isfinite(yaw_rad)) {
    return Eigen::Vector2d::Zero();
  }
  // The position is held only with a settled current (as LOST returns), else the current
  // alone is cancelled (nothing, while it is unknown).
  Eigen::Vector2d v_ground = Eigen::Vector2d::Zero();
  if (observer_.positionSigma() <= config_.lost.max_position_sigma_m && observer_.currentUsable()) {
    if (!hold_valid_) {
      hold_point_ = observer_.position();
      hold_valid_ = true;
    }
    v_ground = s.hold_gain_per_s * (hold_point_ - observer_.position());
    const double speed = v_ground.norm();
    if (speed > s.hold_speed_m_s) v_ground *= s.hold_speed_m_s / speed;
  }
  return forceForGroundVelocity(v_ground, yaw_rad);
}

void HomingController::updateObserver(const TargetView& v, const ControllerInputs& in,
                                      double dt_s) {
  // Pressed on the board the model (thrust against drag) does not apply: the board holds
  // the vehicle, which is where it was at contact; nothing is integrated.
  if (state_ == HomingState::kDocked) return;
  const double yaw = in.attitude.yaw_rad;
  observer_.predict(dt_s, yaw, in.attitude.yaw_rate_rad_s, last_achieved_[kSurge],
                    last_achieved_[kSway]);
  if (v.seen && (!observed_ || v.t_ns != observed_t_ns_)) {
    observed_ = true;
    observed_t_ns_ = v.t_ns;
    observer_.update(
        Eigen::Vector2d(v.range_m * std::cos(v.bearing_rad), v.range_m * std::sin(v.bearing_rad)),
        yaw);
  }
}

HomingController::StateDemand HomingController::runSafe(const FailsafeStatus& fs) const {
  StateDemand d;
  if (fs.action == FailsafeAction::kSafeSurface) {
    d.heave_fixed = true;
    d.fixed_heave_n = -config_.safe.surface_heave_n;
  } else {
    d.thrusters_off = true;
  }
  return d;
}

// Pointing at a target that moves across the view (it is moved, or a current sets the
// vehicle sideways) is following a ramp: the yaw PID's derivative acts on the gyro rate and
// so resists the very turn it must make, leaving a lag of kd x rate / kp (measured in
// scenario D: 4.5-5 degrees all the way in, the nose 0.12 m off the centre at contact). Fed
// forward as kd x (line-of-sight rate), the derivative acts on the bearing's rate instead.
// The rate is the gyro's plus the bearing's change between tracker estimates (not between
// control steps, which may be a few ms apart), filtered.
void HomingController::updateLosRate(const TargetView& v, const ControllerInputs& in) {
  const TargetEstimate& t = in.target;
  const bool pointing = v.seen && (state_ == HomingState::kAlign || state_ == HomingState::kHome);
  if (state_ == HomingState::kHome && blind_) {
    // Docking blind: the last rate is kept (see runHome()).
  } else if (!pointing) {
    los_valid_ = false;
    los_rate_rad_s_ = 0.0;
  } else if (!los_valid_) {
    los_valid_ = true;
    last_bearing_rad_ = v.bearing_rad;
    last_estimate_ns_ = t.t_ns;
  } else if (t.t_ns > last_estimate_ns_) {
    const double dt_e = seconds(t.t_ns - last_estimate_ns_);
    const double raw =
        in.attitude.yaw_rate_rad_s + wrapPi(v.bearing_rad - last_bearing_rad_) / dt_e;
    if (std::isfinite(raw)) {
      los_rate_rad_s_ += dt_e / (kLosRateFilterS + dt_e) * (raw - los_rate_rad_s_);
      los_rate_rad_s_ = std::clamp(los_rate_rad_s_, -kMaxLosRateRadS, kMaxLosRateRadS);
    }
    last_bearing_rad_ = v.bearing_rad;
    last_estimate_ns_ = t.t_ns;
  }
}

// At most one transition per step (leaving SAFE is one: SEARCH runs a step first).
void HomingController::transition(const TargetView& view, const ControllerInputs& in,
                                  const FailsafeStatus& fs) {
  const std::int64_t now = in.now_ns;
  const double yaw = in.attitude.yaw_rad;
  const bool safe = fs.action == FailsafeAction::kKill || fs.action == FailsafeAction::kSafeStop ||
                    fs.action == FailsafeAction::kSafeSurface;
  if (safe) {
    if (state_ != HomingState::kSafe) enter(HomingState::kSafe, now, yaw);
  } else if (state_ == HomingState::kSafe) {
    enter(HomingState::kSearch, now, yaw);
  } else {
    switch (state_) {
      case HomingState::kSearch:
        leaveSearch(view, now, yaw);
        break;
      case HomingState::kAlign:
        leaveAlign(view, now, yaw);
        break;
      case HomingState::kHome:
        leaveHome(view, in, yaw);
        break;
      case HomingState::kDocked:
        leaveDocked(in, yaw);
        break;
      case HomingState::kLost:
        leaveLost(view, now, yaw);
        break;
      case HomingState::kSafe:
        break;
    }
  }
}

// The control law of the state this step ends in.
HomingController::StateDemand HomingController::runState(const TargetView& view,
                                                         const FailsafeStatus& fs, std::int64_t now,
                                                         double yaw, double dt_s,
                                                         double time_in_state_s) {
  switch (state_) {
    case HomingState::kSearch:
      return runSearch(now, yaw, dt_s);
    case HomingState::kAlign:
      return runAlign(view, yaw);
    case HomingState::kHome:
      return runHome(view, yaw, dt_s);
    case HomingState::kLost:
      return runLost(now, yaw);
    case HomingState::kDocked:
      return runDocked(time_in_state_s, yaw);
    case HomingState::kSafe:
      return runSafe(fs);
  }
  return {};
}

// ---- One period -----------------------------------------------------------------------------

ControllerOutput HomingController::step(const ControllerInputs& in) {
  const ControllerConfig& c = config_;
  const std::int64_t now = in.now_ns;
  const double yaw = in.attitude.yaw_rad;
  double dt_s = c.period_s;
  int missed_deadlines = 0;
  if (!started_) {
    started_ = true;
    state_since_ns_ = now;
    yaw_demand_rad_ = std::isfinite(yaw) ? yaw : 0.0;
    last_yaw_rad_ = yaw_demand_rad_;
    depth_demand_m_ = c.search.depths_m[depth_index_];
    depth_step_ns_ = now;
    turned_rad_ = 0.0;
  } else {
    dt_s = std::clamp(seconds(now - last_ns_), 0.0, c.max_dt_s);
    // Whole periods that went by without a step, beyond the one this step ends.
    const auto period_ns = static_cast<std::int64_t>(std::llround(c.period_s * 1e9));
    if (period_ns > 0 && now - last_ns_ > period_ns) {
      missed_deadlines =
          static_cast<int>(std::min<std::int64_t>((now - last_ns_) / period_ns - 1, 1'000'000));
    }
  }
  last_ns_ = now;

  FailsafeInputs fi;
  fi.kill_switch = in.kill_switch;
  fi.kill_switch_t_ns = in.kill_switch_t_ns;
  fi.leak = in.leak;
  fi.leak_t_ns = in.leak_t_ns;
  fi.can_bus_off = in.can_bus_off;
  fi.imu_t_ns = in.attitude.t_ns;
  fi.depth_t_ns = in.depth_t_ns;
  fi.depth_m = in.depth_m;
  fi.camera_t_ns = in.camera_t_ns;
  fi.esc_t_ns = in.esc_t_ns;
  fi.heave_demand_fraction = heave_demand_fraction_;
  fi.missed_deadlines = missed_deadlines;
  const FailsafeStatus fs = failsafe_.update(now, fi);

  ControllerOutput out;
  out.failsafe = fs;
  out.thruster_count = allocator_.thrusterCount();
  const TargetView view = viewOf(in);
  updateObserver(view, in, dt_s);

  transition(view, in, fs);
  const double time_in_state = seconds(now - state_since_ns_);
  const StateDemand d = runState(view, fs, now, yaw, dt_s, time_in_state);
  updateLosRate(view, in);
  // A non-finite yaw sample (a bad IMU frame) must not stick in the held demand.
  if (!std::isfinite(yaw_demand_rad_)) yaw_demand_rad_ = std::isfinite(yaw) ? yaw : 0.0;

  out.state = state_;
  out.yaw_demand_rad = yaw_demand_rad_;
  out.depth_demand_m = depth_demand_m_;
  out.target_seen = view.seen;
  out.bearing_rad = view.bearing_rad;
  out.range_m = view.range_m;
  out.search_depth_index = depth_index_;
  out.time_in_state_s = time_in_state;
  out.current_world_m_s = observer_.current();
  out.current_sigma_m_s = observer_.currentSigma();
  out.target_position_valid = observer_.hasPosition();
  out.target_from_vehicle_world_m = observer_.targetFromVehicle();
  out.target_position_sigma_m = observer_.positionSigma();

  heave_demand_fraction_ = 0.0;
  if (d.thrusters_off) {
    // Kill, SAFE stop, DOCKED stop: exactly zero, no rate limit, no allocation rounding.
    resetPids();
    last_achieved_.setZero();
    return out;
  }
  Wrench w = Wrench::Zero();
  if (d.heave_fixed) {
    resetPids();
    w[kHeave] = d.fixed_heave_n;
  } else {
    w[kYaw] = yaw_pid_.updateWithRate(yaw_demand_rad_, yaw, in.attitude.yaw_rate_rad_s, dt_s,
                                      yaw_pid_.config().kd * los_rate_rad_s_);
    if (fs.action == FailsafeAction::kAscend) {
      w[kHeave] = -c.depth.ascend_heave_n;
      depth_pid_.reset(w[kHeave]);  // resume from the ascent, bumplessly
    } else if (in.depth_t_ns == kNeverNs) {
      // No depth yet: 0 m is not a measurement. Running the PID on it and then on the first
      // sample would kick its derivative (0 -> 1 m in one step: -800 N before the limits)
      // and back-calculation would wind ~10 N into the integral, which the integral zone then
      // unwinds at ki x error (measured in scenario D: the vehicle held 0.15 m too deep for
      // the whole approach). The PID starts fresh on the first sample.
      w[kHeave] = 0.0;
      depth_pid_.reset();
    } else {
      w[kHeave] = depth_pid_.update(depth_demand_m_, in.depth_m, dt_s);
    }
    w[kSurge] = d.surge_n;
    w[kSway] = d.sway_n;
    const double limit =
        std::max(std::abs(c.depth_pid.output_min), std::abs(c.depth_pid.output_max));
    heave_demand_fraction_ = limit > 0.0 ? w[kHeave] / limit : 0.0;
  }
  const Allocation a = allocator_.allocate(w);
  out.wrench = w;
  out.achieved = a.achieved;
  last_achieved_ = a.achieved;
  out.thrusters = a.commands;
  out.saturated = a.saturated;
  return out;
}

}  // namespace ssl::control
