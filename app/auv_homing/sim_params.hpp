// The service's parameters against the simulated vehicle: the differences, the wiring, exact
// params.
#pragma once

#include <string>
#include <vector>

#include "service_params.hpp"
#include "sim/hal/sim_vehicle_nodes.hpp"
#include "sim/sim_world.hpp"

namespace ssl::auv_homing {

// With hal: sim the service takes its camera model, camera mount, allocation, depth constants
// and ADC scale from its own configuration, as on the vehicle: the simulator is the world, and
// the service may be wrong about it (model mismatch, issue 16). This lists where `params`
// differs from the vehicle and world the simulator runs (`sim` as loaded; its world's
// vehicle_errors are applied first, sim::asRun): one line per quantity, naming the
// configuration's field and both values ("camera.calibration: fx 500 px, the simulated camera's
// 515 px"). Empty when the service knows the simulated vehicle exactly. auv-homing prints them as
// warnings at start-up; they are not errors, since testing a wrong calibration is the point.
std::vector<std::string> simDifferences(const ServiceParams& params, const sim::SimConfig& sim);

// The bus wiring, which must agree (not a model the service can be wrong about, but which
// simulated node it listens to): can.imu, can.depth and can.collision's node ids (0: any) against
// the simulated nodes', and the thruster count against the simulated vehicle's. The error names
// the field and both values.
Status checkSimWiring(const ServiceParams& params, const sim::SimConfig& sim,
                      const sim::SimNodesConfig& nodes);

// For tests whose point is not the configuration: overwrites in `params` what the simulator
// defines, so the service knows the simulated vehicle exactly: the camera model and extrinsics
// of the simulated camera (as run, with the world's vehicle_errors), the target, the allocation
// matrix of its thrusters (column i: the wrench of thruster i at full forward thrust,
// [F d; r x F d]), the thruster count, the sensors' node ids (SimNodesConfig), the water density
// and surface pressure, and the collision ADC scale. The rest (gains, timeouts, tracker) is left
// as given. auv-homing and the scenario runner do not call it: they run the configuration's.
Status applySimVehicle(const sim::SimConfig& sim, const sim::SimNodesConfig& nodes,
                       ServiceParams& params);

}  // namespace ssl::auv_homing
