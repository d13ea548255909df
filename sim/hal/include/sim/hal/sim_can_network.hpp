// SimCanNetwork: a virtual CAN bus joining the vehicle computer and the simulated nodes.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::sim {

// Like vcan: a frame sent on one endpoint reaches every other endpoint (not its sender),
// stamped with the shared clock at send time. Two kinds of endpoints:
//  - vehicleBus(): the homing service's hal::CanBus. Its send()/receive() may run in
//    another thread than the simulator (the real-time demo): frames cross in two lock-free
//    SPSC rings, so neither side ever waits.
//  - addNodeBus(): one per simulated node (IMU, pressure sensor, ESCs...), used only by the
//    simulator's thread.
// The simulator's thread calls pump() to hand the vehicle's frames to the nodes. Frames
// that find a full receive queue are lost and counted in that endpoint's rx_overflow, as a
// socket buffer overflow. Memory is fixed at construction; nothing allocates afterwards.
class SimCanNetwork {
 public:
  static constexpr std::size_t kMaxNodes = 16;
  static constexpr std::size_t kVehicleQueue = 2048;  // frames each way (ring size)
  static constexpr std::size_t kNodeQueue = 512;

  // `clock` stamps the frames (hal::SteadyClock in real time, the simulated time in
  // lock-step); it must outlive the network and be readable from both threads.
  explicit SimCanNetwork(const hal::Clock& clock);
  ~SimCanNetwork();
  SimCanNetwork(const SimCanNetwork&) = delete;
  SimCanNetwork& operator=(const SimCanNetwork&) = delete;

  [[nodiscard]] hal::CanBus& vehicleBus();
  // A new endpoint for a simulated node; nullptr when kMaxNodes are in use. Set-up only.
  [[nodiscard]] hal::CanBus* addNodeBus();
  // Simulator thread: delivers what the vehicle sent since the last call to every node.
  // Returns the frames moved.
  std::size_t pump();

  // Fault injection (simulator thread): the vehicle's controller state. kBusOff makes its
  // send() fail with kError (counted in bus_off_count on entry); back to kErrorActive is
  // the recovery.
  void setVehicleBusState(hal::CanBusState state);

  class VehicleEnd;
  class NodeEnd;

 private:
  void broadcastFromNode(const hal::CanFrame& frame, const NodeEnd* sender);

  const hal::Clock& clock_;
  std::unique_ptr<VehicleEnd> vehicle_;
  std::array<std::unique_ptr<NodeEnd>, kMaxNodes> nodes_;
  std::size_t node_count_ = 0;
};

}  // namespace ssl::sim
