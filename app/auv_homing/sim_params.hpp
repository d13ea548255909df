// The service parameters that follow from the simulated vehicle (camera, thrusters, node ids).
#pragma once

#include "service_params.hpp"
#include "sim/hal/sim_vehicle_nodes.hpp"
#include "sim/sim_world.hpp"

namespace ssl::auv_homing {

// Overwrites in `params` what the simulator defines: the camera model and extrinsics of the
// simulated camera, the target, the allocation matrix of its thrusters (column i: the
// wrench of thruster i at full forward thrust, [F d; r x F d]), the thruster count, the
// sensors' node ids (SimNodesConfig), the water density and surface pressure, and the
// collision ADC scale. The rest (gains, timeouts, tracker) is left as given.
Status applySimVehicle(const sim::SimConfig& sim, const sim::SimNodesConfig& nodes,
                       ServiceParams& params);

}  // namespace ssl::auv_homing
