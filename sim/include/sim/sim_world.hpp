// SimWorld: the simulated vehicle, water, target and sensors, stepped in lock-step by the caller.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/image.hpp"
#include "base/result.hpp"
#include "sim/collision_sensor.hpp"
#include "sim/depth_sensor.hpp"
#include "sim/imu_sensor.hpp"
#include "sim/sensor_samples.hpp"
#include "sim/sim_camera.hpp"
#include "sim/target_track.hpp"
#include "sim/vehicle_errors.hpp"
#include "sim/vehicle_model.hpp"
#include "sim/vehicle_params.hpp"
#include "sim/water_current.hpp"
#include "target/target.hpp"

namespace ssl::sim {

// The vehicle and what it carries (sim/config/starbug.yaml).
struct VehicleConfig {
  VehicleParams vehicle;
  ImuParams imu;
  DepthParams depth;
  CollisionParams collision;
  CameraParams camera;
};

// Where the vehicle starts (at rest, thrusters off).
struct VehicleStart {
  Eigen::Vector3d position_world_m = Eigen::Vector3d(0.0, 0.0, 1.0);  // CG, NED
  double heading_rad = 0.0;
};

// The world of a run (a scenario file: water, current, target and its schedule).
struct WorldConfig {
  EnvironmentParams environment;
  WaterOptics optics;
  CurrentParams current;
  TargetGeometry target = TargetGeometry::defaultA3();
  TargetPlacement placement;
  std::vector<Distractor> distractors;  // false targets (scenario E), rendered by the camera
  // What the camera sees where its rays miss the target (resampled to the frame); empty:
  // the camera's uniform background_dn.
  Image<std::uint8_t> background_image;
  VehicleStart start;
  // Fixed integration step (ns), 1-5 ms sensible; sensor periods must be >= it. Sample
  // times fall on this grid: a sensor is sampled at the first step at or after it is due.
  std::int64_t step_ns = 2'000'000;
  // The files the world file named and read (target.geometry_file, background_image), as
  // resolved: what a start-up check of the files' permissions must look at besides it.
  std::vector<std::string> files;
  // How this world's vehicle differs from its vehicle file (model mismatch): SimWorld runs
  // withVehicleErrors(vehicle, vehicle_errors).
  VehicleErrors vehicle_errors;
};

struct SimConfig {
  VehicleConfig vehicle;
  WorldConfig world;
};

// The configuration as SimWorld runs it: the vehicle with the world's vehicle_errors applied
// (withVehicleErrors), which are then cleared.
SimConfig asRun(const SimConfig& given);

// Checks the whole configuration; the message names the field ("vehicle.imu.rate_hz: ...",
// "world.placement.schedule[2].t_s: ...").
std::optional<std::string> validateSimConfig(const SimConfig& config);

// Receives the samples a step produces, synchronously, in time order (samples due at the
// same step: IMU, depth, collision, frame). Defaults ignore them.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void onImu(const ImuSample& /*sample*/) {}
  virtual void onDepth(const DepthSample& /*sample*/) {}
  virtual void onCollision(const CollisionSample& /*sample*/) {}
  // A frame is due; call SimWorld::renderFrame(frame) for its pixels (now or later).
  virtual void onFrame(const FrameEvent& /*frame*/) {}
};

// Ground truth for scenario checks and telemetry.
struct Truth {
  std::int64_t t_ns = 0;
  VehicleState vehicle;
  TargetTrack::State target;
  // The target's centroid in the body frame, and the nose's distance to it (m).
  Eigen::Vector3d target_in_body_m = Eigen::Vector3d::Zero();
  double nose_to_target_m = 0.0;
  NoseContact contact;
  Eigen::Vector3d current_world_m_s = Eigen::Vector3d::Zero();
};

struct SimCounters {
  std::uint64_t steps = 0;
  std::uint64_t nan_commands = 0;  // commands that were NaN (taken as 0)
  std::uint64_t imu_samples = 0;
  std::uint64_t depth_samples = 0;
  std::uint64_t collision_samples = 0;
  std::uint64_t frames = 0;
};

// Lock-step simulation: step(dt) advances simulated time by whole integration steps as fast
// as the CPU allows, and is deterministic: the same configuration, seed and sequence of
// calls give bit-identical samples and states. Time is only what step() is told. Nothing
// here reads a clock or does I/O; step() allocates nothing (rendering a frame does).
class SimWorld {
 public:
  static Result<SimWorld> create(const SimConfig& config, std::uint64_t seed);

  // Thruster commands in [-1, 1] (clamped; NaN counts as 0), one per thruster in the
  // order of the configuration; held until the next call. Refuses a wrong count.
  Status setThrusterCommands(std::span<const double> commands);

  // Advances simulated time by dt_ns (>= 0). Time moves in whole integration steps; a
  // remainder is carried to the next call, so step(1 ms) twice equals step(2 ms) once.
  // Samples that fall due are handed to `sink` (may be null) as they are taken.
  void step(std::int64_t dt_ns, SampleSink* sink = nullptr);

  // Simulated time (ns since the start) of the current state.
  [[nodiscard]] std::int64_t timeNs() const { return t_ns_; }
  [[nodiscard]] const VehicleState& vehicle() const { return state_; }
  // Replaces the vehicle's state (tests, scenario set-up).
  void setVehicleState(const VehicleState& state) { state_ = state; }
  [[nodiscard]] Truth truth() const;

  // Pixels of a frame handed to onFrame (see SimCamera::render).
  [[nodiscard]] Image<std::uint8_t> renderFrame(const FrameEvent& frame) const {
    return camera_.render(frame);
  }

  // The configuration as run (asRun(): the world's vehicle errors applied to the vehicle).
  [[nodiscard]] const SimConfig& config() const { return config_; }
  [[nodiscard]] const VehicleModel& model() const { return model_; }
  [[nodiscard]] const SimCamera& camera() const { return camera_; }
  [[nodiscard]] SimCamera& camera() { return camera_; }
  [[nodiscard]] const TargetTrack& targetTrack() const { return track_; }
  [[nodiscard]] const WaterCurrent& current() const { return current_; }
  [[nodiscard]] const SimCounters& counters() const { return counters_; }
  [[nodiscard]] std::span<const double> thrusterCommands() const {
    return {commands_.data(), static_cast<std::size_t>(model_.thrusterCount())};
  }

 private:
  SimWorld() = default;
  void emitSamples(SampleSink* sink);

  SimConfig config_;
  VehicleModel model_;
  WaterCurrent current_;
  TargetTrack track_;
  ImuSensor imu_;
  DepthSensor depth_;
  CollisionSensor collision_;
  SimCamera camera_;
  BoardExtent board_;

  VehicleState state_;
  std::array<double, kMaxThrusters> commands_{};
  std::int64_t t_ns_ = 0;
  std::int64_t pending_ns_ = 0;
  std::int64_t imu_period_ns_ = 0, depth_period_ns_ = 0, collision_period_ns_ = 0,
               frame_period_ns_ = 0;
  std::int64_t imu_due_ns_ = 0, depth_due_ns_ = 0, collision_due_ns_ = 0, frame_due_ns_ = 0;
  std::uint32_t frame_sequence_ = 0;
  SimCounters counters_;
};

}  // namespace ssl::sim
