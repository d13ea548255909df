// SimVehicleNodes: the vehicle's simulated DroneCAN nodes (AHRS, pressure, collision ADC, ESCs).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hal/dronecan/node.hpp"
#include "sim/hal/sim_can_network.hpp"
#include "sim/sim_world.hpp"

namespace ssl::sim {

// Node ids, priorities and what each node sends, as on the vehicle (docs/architecture.md,
// "HAL and CAN protocol"). Defaults match hal/vehicle's defaults where those have any.
struct SimNodesConfig {
  std::uint8_t ahrs_node_id = 10;       // ahrs.Solution (and RawIMU if enabled)
  std::uint8_t pressure_node_id = 11;   // air_data.StaticPressure, StaticTemperature
  std::uint8_t collision_node_id = 12;  // debug.KeyValue "col" (volts)
  std::uint8_t first_esc_node_id = 20;  // ESC i is node first_esc_node_id + i, esc_index i
  bool publish_raw_imu = false;         // also ahrs.RawIMU (1003)
  // The collision ADC's reference: value = adc / full_scale_adc * reference. With 3.3 V the
  // controller's 300 counts are 0.968 V.
  double adc_reference_v = 3.3;
  double water_temperature_k = 293.15;
  std::int64_t temperature_period_ns = 1'000'000'000;
  std::int64_t esc_status_period_ns = 100'000'000;  // 10 Hz per ESC
  // An ESC that hears no RawCommand for this long stops its motor (its own failsafe).
  std::int64_t esc_command_timeout_ns = 500'000'000;
  double esc_supply_v = 16.0;
  std::uint8_t sensor_priority = 16;
  std::uint8_t esc_status_priority = 24;
};

// Fault injection: what the nodes get wrong (issue 9's faults; set from the simulator's
// thread, e.g. by a test's fault schedule). A silent node sends nothing at all (no heartbeat
// either: it is dead or unplugged); the others keep their heartbeats.
struct SimNodeFaults {
  bool imu_silent = false;
  bool imu_non_finite = false;  // the AHRS reports NaN attitude and +Inf rates
  bool depth_silent = false;
  bool depth_stuck = false;  // the pressure sensor repeats its last reading
  bool collision_silent = false;
  bool escs_silent = false;  // the ESCs neither obey RawCommand nor report (unpowered)
};

struct SimNodesCounters {
  std::uint64_t published = 0;       // transfers published by the nodes
  std::uint64_t publish_failed = 0;  // publish() did not return kOk
  std::uint64_t raw_commands = 0;    // RawCommand transfers received (by ESC 0)
  std::uint64_t bad_raw_commands = 0;
  std::uint64_t esc_timeouts = 0;  // transitions into "no command: stopped", per ESC
};

// Publishes the world's samples as the vehicle's nodes would (SampleSink: IMU, depth and
// collision samples become transfers at once) and runs the ESCs: each hears RawCommand,
// takes cmd[esc_index] (int14 / 8191, clamped to [-1, 1]) and, in poll(), hands the
// commands to the world and reports esc.Status. Every node sends its NodeStatus heartbeat.
// Simulator thread only; allocates only in the constructor.
class SimVehicleNodes final : public SampleSink {
 public:
  // One ESC per thruster of `vehicle`, in its order; the sensors' parameters give the
  // reported variances and the ADC's full scale.
  SimVehicleNodes(SimCanNetwork& network, const VehicleConfig& vehicle,
                  const SimNodesConfig& config);
  ~SimVehicleNodes() override;
  SimVehicleNodes(const SimVehicleNodes&) = delete;
  SimVehicleNodes& operator=(const SimVehicleNodes&) = delete;

  void onImu(const ImuSample& sample) override;
  void onDepth(const DepthSample& sample) override;
  void onCollision(const CollisionSample& sample) override;

  // Pumps the network, runs every node (heartbeats, reception), applies the ESC timeout,
  // sets the world's thruster commands and sends esc.Status when due.
  void poll(std::int64_t now_ns, SimWorld& world);

  void setFaults(const SimNodeFaults& faults) { faults_ = faults; }
  [[nodiscard]] const SimNodeFaults& faults() const { return faults_; }

  // The commands the ESCs apply now (after their timeout), one per thruster.
  [[nodiscard]] std::span<const double> escCommands() const {
    return {esc_cmd_.data(), static_cast<std::size_t>(thruster_count_)};
  }
  [[nodiscard]] const SimNodesCounters& counters() const { return counters_; }

 private:
  class EscHandler;
  struct Node;
  void count(hal::IoResult r);

  SimCanNetwork& network_;
  SimNodesConfig config_;
  int thruster_count_ = 0;
  double adc_full_scale_ = 1023.0;
  float pressure_variance_pa2_ = 0.0F;
  std::unique_ptr<Node> ahrs_, pressure_, collision_node_;
  std::vector<std::unique_ptr<Node>> escs_;
  std::unique_ptr<EscHandler> esc_handler_;
  std::array<double, kMaxThrusters> esc_cmd_{};
  std::int64_t next_status_ns_ = 0;
  std::int64_t next_temperature_ns_ = 0;
  std::int64_t last_imu_ns_ = -1;
  float stuck_pressure_pa_ = 0.0F;  // the last reading before depth_stuck
  SimNodesCounters counters_;
  SimNodeFaults faults_;
};

}  // namespace ssl::sim
