// SimHal: the simulated world behind the HAL: a CAN bus with the vehicle's nodes, a camera.
#pragma once

#include <cstdint>

#include "hal/camera.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "sim/hal/sim_camera_device.hpp"
#include "sim/hal/sim_can_network.hpp"
#include "sim/hal/sim_vehicle_nodes.hpp"
#include "sim/sim_world.hpp"

namespace ssl::sim {

// hal::Clock reading the world's simulated time: the clock of a lock-step run, where the
// service and the simulator share one thread. Not for the real-time mode (the world's time
// is written by the simulator's thread): use hal::SteadyClock there.
class SimTimeClock final : public hal::Clock {
 public:
  explicit SimTimeClock(const SimWorld& world) : world_(world) {}
  [[nodiscard]] std::int64_t nowNs() const override { return world_.timeNs(); }

 private:
  const SimWorld& world_;
};

// What the homing service sees of the simulated vehicle, through the HAL interfaces:
// canBus() carries the DroneCAN traffic of the AHRS, the pressure sensor, the collision
// ADC and the ESCs (SimVehicleNodes), camera() delivers the rendered frames. advance() is
// the simulator's side: it steps the world, publishes its samples as they fall due, queues
// its frames, then lets the ESCs apply the latest RawCommand. Call it from one thread; the
// service may use canBus() and camera() from others.
class SimHal final : public SampleSink {
 public:
  // `world` and `clock` must outlive this. `clock` stamps the CAN frames and the camera
  // frames: SimTimeClock(world) in lock-step, hal::SteadyClock in real time (then give the
  // camera a sleep function so acquire() can wait).
  SimHal(SimWorld& world, const hal::Clock& clock, const SimNodesConfig& nodes = {},
         SimCameraDevice::SleepFn sleep_for = {});

  [[nodiscard]] hal::CanBus& canBus() { return network_.vehicleBus(); }
  [[nodiscard]] hal::Camera& camera() { return camera_; }
  [[nodiscard]] SimCanNetwork& network() { return network_; }
  [[nodiscard]] SimVehicleNodes& nodes() { return nodes_; }
  [[nodiscard]] SimCameraDevice& cameraDevice() { return camera_; }
  [[nodiscard]] SimWorld& world() { return world_; }

  // Advances the world by dt_ns (see SimWorld::step), then runs the nodes at the clock's
  // time. The ESCs' commands take effect from the next advance(): step in small slices
  // (the integration step, or a few) for a command latency like the real bus's.
  void advance(std::int64_t dt_ns);

  // Whether advance() renders due frames (true) or skips them (counted as dropped by the
  // camera's sequence gaps), e.g. for a fast lock-step run that does not use the camera.
  void setRenderFrames(bool render) { render_frames_ = render; }

  void onImu(const ImuSample& s) override { nodes_.onImu(s); }
  void onDepth(const DepthSample& s) override { nodes_.onDepth(s); }
  void onCollision(const CollisionSample& s) override { nodes_.onCollision(s); }
  void onFrame(const FrameEvent& f) override;

 private:
  SimWorld& world_;
  const hal::Clock& clock_;
  SimCanNetwork network_;
  SimVehicleNodes nodes_;
  SimCameraDevice camera_;
  bool render_frames_ = true;
};

}  // namespace ssl::sim
