// Parameters of the simulated vehicle: rigid body, hydrodynamics, hydrostatics, thrusters.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "base/vehicle_limits.hpp"

namespace ssl::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// State arrays are sized by ssl::kMaxThrusters (base/vehicle_limits.hpp).
using ssl::kMaxThrusters;

// The water and the planet. Fresh water by default (the paper's test tank).
struct EnvironmentParams {
  double water_density_kg_m3 = 1000.0;
  double gravity_m_s2 = 9.81;
  // Absolute pressure at the surface (what a pressure sensor reads at depth 0).
  double surface_pressure_pa = 101325.0;
};

// Fossen's model in the body frame (x forward, y right, z down), origin at the centre of
// gravity (CG), axes the principal axes of inertia, so M_RB = diag(m, m, m, Ix, Iy, Iz).
// Hydrodynamic coefficients are given as positive magnitudes, in the order of
// nu = (u, v, w, p, q, r): added mass (-X_udot, -Y_vdot, -Z_wdot, -K_pdot, -M_qdot, -N_rdot),
// linear damping (-X_u, ..., -N_r) and quadratic damping (-X_|u|u, ..., -N_|r|r).
struct RigidBodyParams {
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();  // Ix, Iy, Iz about the CG
  Vector6d added_mass = Vector6d::Zero();                   // kg (u, v, w), kg m^2 (p, q, r)
  Vector6d linear_damping = Vector6d::Zero();               // N/(m/s), N m/(rad/s)
  Vector6d quadratic_damping = Vector6d::Zero();            // N/(m/s)^2, N m/(rad/s)^2
  // Displaced volume when fully submerged: buoyancy B = rho g V.
  double displaced_volume_m3 = 0.0;
  // Centre of buoyancy relative to the CG, body frame; z < 0 (above the CG) gives the
  // restoring moments in roll and pitch.
  Eigen::Vector3d centre_of_buoyancy_m = Eigen::Vector3d::Zero();
  // Height of the hull: near the surface the buoyancy falls linearly from B (CG at depth
  // hull_height / 2) to 0 (CG at height hull_height / 2 above the water), so a positively
  // buoyant vehicle floats instead of flying out of the water.
  double hull_height_m = 0.3;
};

// One thruster. Its force is along `direction` (a unit vector in the body frame; positive
// command pushes the vehicle along it) applied at `position_m` (relative to the CG). The
// command c in [-1, 1] asks for c * max_forward_n (c >= 0) or c * max_reverse_n (c < 0):
// the ESC's command-to-thrust curve is taken as linearised. The delivered force follows
// the asked one with a first-order lag of `time_constant_s` (0: immediate).
struct ThrusterParams {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double max_forward_n = 0.0;
  double max_reverse_n = 0.0;
  double time_constant_s = 0.0;
};

struct VehicleParams {
  std::string name;
  RigidBodyParams body;
  std::vector<ThrusterParams> thrusters;  // at most kMaxThrusters
  // The tip of the nose (where the collision sensor's bumper sits), body frame.
  Eigen::Vector3d nose_m = Eigen::Vector3d::Zero();
};

// Checks the parameters; returns a message naming the offending field
// ("body.mass_kg: must be > 0, got 0", "thrusters[2].direction: must not be zero") or
// nothing. Thruster directions need not be unit vectors: the model normalises them.
std::optional<std::string> validateVehicle(const VehicleParams& params);
std::optional<std::string> validateEnvironment(const EnvironmentParams& params);

}  // namespace ssl::sim
