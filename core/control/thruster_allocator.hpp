// ThrusterAllocator: wrench demand -> thruster commands in [-1, 1], keeping yaw when saturated.
#pragma once

#include <Eigen/Core>
#include <array>

#include "base/result.hpp"
#include "base/vehicle_limits.hpp"
#include "control/wrench.hpp"

namespace ssl::control {

using ssl::kMaxThrusters;  // base/vehicle_limits.hpp

// Commands of up to kMaxThrusters thrusters, each in [-1, 1]; entries past the vehicle's
// thruster count are 0.
using ThrusterCommands = Eigen::Matrix<double, kMaxThrusters, 1>;

// The vehicle's thruster geometry and how to share the work.
struct AllocationConfig {
  int thruster_count = 0;  // 1..kMaxThrusters
  // Allocation matrix B: column i is the wrench [X Y Z K M N] (N, N m, vehicle frame) that
  // thruster i produces at command +1 (its full forward thrust along its axis, and the torque
  // of that force about the vehicle origin). Columns past thruster_count are ignored.
  Eigen::Matrix<double, kAxes, kMaxThrusters> matrix =
      Eigen::Matrix<double, kAxes, kMaxThrusters>::Zero();
  // Cost of using each thruster (> 0): the allocation minimises sum w_i u_i^2, so a thruster
  // with a larger weight is used less (e.g. a weaker or noisier one).
  std::array<double, kMaxThrusters> weights = {1, 1, 1, 1, 1, 1, 1, 1};
  // Saturation priority of each axis, 0 = kept first. When the demand needs more than the
  // thrusters can give, the axes of the highest level are allocated first, and each lower
  // level gets the authority that is left (scaled down as a whole). Default: roll, pitch and
  // yaw first (attitude and heading), then heave (depth), then surge and sway.
  std::array<int, kAxes> axis_priority = {2, 2, 1, 0, 0, 0};
};

// What allocate() produced.
struct Allocation {
  ThrusterCommands commands = ThrusterCommands::Zero();  // in [-1, 1]
  Wrench achieved = Wrench::Zero();  // B * commands: what the thrusters actually produce
  // Fraction of each priority level's demand that was allocated (1: all of it).
  std::array<double, kAxes> level_scale = {1, 1, 1, 1, 1, 1};
  bool saturated = false;  // the demand was not feasible and had to be scaled
};

// Maps a wrench demand to thruster commands by the weighted pseudo-inverse of B, computed once
// by create() (an SVD, which may allocate: configuration time only); allocate() allocates
// nothing.
//
// - Feasible demands (those whose weighted minimum-norm commands are all within [-1, 1])
//   are met exactly when they lie in B's range (all of them when B has rank 6; otherwise
//   the least-squares wrench: an uncontrollable axis, e.g. roll on a vehicle without roll
//   authority, gets what its coupling gives).
// - Otherwise, level by level in priority order, each level's commands are scaled by the
//   largest factor in [0, 1] that keeps every command within [-1, 1] given the levels
//   already allocated. So yaw keeps its full authority while surge and sway are reduced,
//   and if yaw alone saturates it is scaled (its direction kept) and the lower levels get
//   nothing. The priority levels are computed separately (linearity of B+), so this costs
//   one 8x6 product per level.
class ThrusterAllocator {
 public:
  // Checks the configuration (field names as in AllocationConfig, prefixed "allocation.")
  // and computes the pseudo-inverse.
  static Result<ThrusterAllocator> create(const AllocationConfig& config);

  [[nodiscard]] Allocation allocate(const Wrench& demand) const;

  [[nodiscard]] int thrusterCount() const { return config_.thruster_count; }
  // The axis can be commanded independently of the others (its unit wrench is in B's range).
  [[nodiscard]] bool controllable(int axis) const { return controllable_[axis]; }
  // Rank of B (number of independent wrench directions the thrusters span).
  [[nodiscard]] int rank() const { return rank_; }
  // The weighted pseudo-inverse (rows past thrusterCount() are 0).
  [[nodiscard]] const Eigen::Matrix<double, kMaxThrusters, kAxes>& pseudoInverse() const {
    return pinv_;
  }
  [[nodiscard]] const AllocationConfig& config() const { return config_; }

 private:
  ThrusterAllocator() = default;

  AllocationConfig config_;
  Eigen::Matrix<double, kMaxThrusters, kAxes> pinv_ =
      Eigen::Matrix<double, kMaxThrusters, kAxes>::Zero();
  std::array<bool, kAxes> controllable_ = {};
  int rank_ = 0;
  std::array<int, kAxes> levels_ = {};  // distinct priorities, ascending
  int level_count_ = 0;
};

}  // namespace ssl::control
