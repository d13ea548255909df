// The values the homing service's threads hand to each other (all trivially copyable, fixed size).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "base/vehicle_limits.hpp"
#include "control/homing_controller.hpp"
#include "geometry/landmark_pose.hpp"
#include "target/landmark.hpp"
#include "tracking/attitude_sample.hpp"
#include "tracking/track_estimate.hpp"

namespace ssl::auv_homing {

// Vision -> tracker (SPSC ring): one processed frame.
struct Observation {
  // noexcept: the rings construct every slot up front (their members cannot throw here).
  Observation() noexcept = default;
  std::int64_t t_capture_ns = 0;  // the frame's capture time (the camera's clock)
  std::int64_t t_done_ns = 0;     // when detection and pose estimation finished
  std::uint32_t sequence = 0;     // the camera's frame counter
  bool full_frame = true;         // searched in full (false: ROIs around the prediction)
  LandmarkList landmarks;
  geometry::PoseEstimate pose;
};

// CAN thread -> tracker (SPSC ring): the vehicle's attitude at one IMU sample.
using AttitudeSample = tracking::AttitudeSample;

// CAN thread -> controller (triple buffer): the latest of every sensor, with its time
// (control::kNeverNs if never received).
struct SensorSnapshot {
  // noexcept: the rings construct every slot up front (their members cannot throw here).
  SensorSnapshot() noexcept = default;
  control::Attitude attitude;
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  double depth_m = 0.0;
  std::int64_t depth_t_ns = control::kNeverNs;
  int collision_adc = 0;
  std::int64_t collision_t_ns = control::kNeverNs;
  bool kill_switch = false;
  std::int64_t kill_switch_t_ns = control::kNeverNs;
  bool leak = false;
  std::int64_t leak_t_ns = control::kNeverNs;
  bool can_bus_off = false;
  std::int64_t esc_t_ns = control::kNeverNs;  // the oldest of the ESCs' last esc.Status
};

// Tracker -> controller and -> vision (triple buffer): the estimate and the frame it
// came from.
struct TrackerOutput {
  // noexcept: the rings construct every slot up front (their members cannot throw here).
  TrackerOutput() noexcept = default;
  tracking::TrackEstimate estimate;
  std::int64_t frame_t_ns = 0;  // capture time of the last frame folded in
  bool full_frame = true;
  std::uint32_t sequence = 0;
};

// Controller -> CAN thread (triple buffer): the thruster demand and where it came from.
struct ThrusterDemand {
  // noexcept: the rings construct every slot up front (their members cannot throw here).
  ThrusterDemand() noexcept = default;
  std::array<float, kMaxThrusters> command{};  // [-1, 1]
  int count = 0;
  bool kill = false;            // thrusters off at once (disarm)
  std::int64_t frame_t_ns = 0;  // capture time of the frame behind it (0: none)
  bool full_frame = true;
};

// Controller -> telemetry (SPSC ring): one record per controller step.
struct ControlRecord {
  // noexcept: the rings construct every slot up front (their members cannot throw here).
  ControlRecord() noexcept = default;
  std::int64_t t_ns = 0;
  control::ControllerOutput out;
  SensorSnapshot sensors;
  tracking::TrackStatus track_status = tracking::TrackStatus::kNoTarget;
  Eigen::Vector3d target_vehicle_m = Eigen::Vector3d::Zero();
  // The face's normal the controller was given (control::TargetEstimate).
  Eigen::Vector3d face_normal_vehicle = Eigen::Vector3d::Zero();
  double face_normal_sigma_rad = 0.0;
  double range_m = 0.0;
  double confidence = 0.0;
  int landmarks = 0;
  double latency_ms = 0.0;            // last frame -> command latency seen by the CAN thread
  std::uint64_t deadline_misses = 0;  // control cycles started a period or more late, so far
  bool full_frame = true;  // the frame behind the estimate was searched in full (else ROIs)
};

}  // namespace ssl::auv_homing
