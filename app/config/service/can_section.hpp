// CanSection: auv-homing.yaml's `can:` (the bus, our node, the DroneCAN devices).
#pragma once

#include <string>

#include "drivers/socketcan_bus.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/thrusters.hpp"

namespace ssl::config {

// The CAN bus and the DroneCAN devices on it (hal/vehicle/*.hpp).
struct CanSection {
  drivers::SocketCanConfig bus;    // interface ("can0"), receive buffer, bus-off restart
  hal::dronecan::NodeConfig node;  // our node id (1..125) and heartbeat
  hal::ThrustersConfig thrusters;  // count = the allocation's thruster count unless given
  hal::ImuConfig imu;
  hal::DepthConfig depth;
  hal::CollisionConfig collision;
  // The collision node reports volts; the controller's threshold is in ADC counts.
  double collision_counts_per_volt = 1023.0 / 3.3;  // a 10-bit ADC on 3.3 V
  // Where param.ExecuteOpcode SAVE writes the live-tuned parameters and where start-up reads
  // them back (config/tuning_file.hpp); "" (the default): SAVE answers not ok. A file the
  // service writes, so not next to the configuration under systemd (ProtectSystem=strict, and
  // the configuration must not be writable by the service): /var/lib/auv-homing/.
  std::string params_file;
};

}  // namespace ssl::config
