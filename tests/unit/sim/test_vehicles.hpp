// Vehicles with round numbers for the simulator tests (the analytic checks need simple
// geometry: surge thrusters at the CG's height, the lateral one at the CG).
#pragma once

#include <cmath>

#include "sim/sim_world.hpp"
#include "sim/vehicle_params.hpp"

namespace ssl::sim::testing {

inline constexpr double kMass = 25.0;
inline constexpr double kSurgeMaxFwd = 15.0;
inline constexpr double kSurgeMaxRev = 10.0;
inline constexpr double kSurgeArm = 0.2;  // |y| of the surge thrusters

// Neutral buoyancy in 1000 kg/m^3 water, centre of buoyancy 3 cm above the CG.
inline VehicleParams testVehicle() {
  VehicleParams p;
  p.name = "test";
  RigidBodyParams& b = p.body;
  b.mass_kg = kMass;
  b.inertia_kg_m2 = Eigen::Vector3d(0.5, 2.5, 2.6);
  b.added_mass << 2.5, 20.0, 22.0, 0.1, 1.8, 1.7;
  b.linear_damping << 5.0, 20.0, 20.0, 0.5, 3.0, 2.0;
  b.quadratic_damping << 20.0, 80.0, 80.0, 0.5, 6.0, 4.0;
  b.displaced_volume_m3 = kMass / 1000.0;
  b.centre_of_buoyancy_m = Eigen::Vector3d(0.0, 0.0, -0.03);
  b.hull_height_m = 0.3;
  p.nose_m = Eigen::Vector3d(0.6, 0.0, 0.0);
  const auto thruster = [](const char* name, Eigen::Vector3d pos, Eigen::Vector3d dir) {
    ThrusterParams t;
    t.name = name;
    t.position_m = pos;
    t.direction = dir;
    t.max_forward_n = kSurgeMaxFwd;
    t.max_reverse_n = kSurgeMaxRev;
    t.time_constant_s = 0.1;
    return t;
  };
  p.thrusters = {
      thruster("surge_port", {-0.5, -kSurgeArm, 0.0}, Eigen::Vector3d::UnitX()),
      thruster("surge_starboard", {-0.5, kSurgeArm, 0.0}, Eigen::Vector3d::UnitX()),
      thruster("heave_port", {0.0, -0.25, 0.0}, Eigen::Vector3d::UnitZ()),
      thruster("heave_starboard", {0.0, 0.25, 0.0}, Eigen::Vector3d::UnitZ()),
      thruster("sway", {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitY()),
  };
  return p;
}

// Positive root of lin x + quad x^2 = force: the steady speed under a constant force.
inline double terminalSpeed(double lin, double quad, double force) {
  if (quad == 0.0) return force / lin;
  return (-lin + std::sqrt(lin * lin + 4.0 * quad * force)) / (2.0 * quad);
}

// A world for the world and camera tests: the test vehicle at (0, 0, 1) heading north, its
// camera on the nose, the default target `target_range_m` ahead (north) at the same depth,
// facing it; still, clear water; no sway, no schedule.
inline SimConfig testConfig(double target_range_m = 5.0) {
  SimConfig c;
  c.vehicle.vehicle = testVehicle();
  c.vehicle.camera.position_m = Eigen::Vector3d(0.6, 0.0, 0.0);
  c.vehicle.camera.fps = 20.0;
  c.vehicle.camera.supersample = 2;
  c.vehicle.camera.noise_sigma_dn = 2.0;
  c.vehicle.camera.blur_sigma_px = 0.6;
  c.world.start.position_world_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  c.world.start.heading_rad = 0.0;
  c.world.placement.pose.position_world_m = Eigen::Vector3d(target_range_m, 0.0, 1.0);
  return c;
}

}  // namespace ssl::sim::testing
