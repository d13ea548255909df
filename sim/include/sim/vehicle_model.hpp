// VehicleModel: the 6-DOF rigid-body dynamics of the vehicle (Fossen) and its RK4 step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>

#include "base/result.hpp"
#include "sim/vehicle_params.hpp"

namespace ssl::sim {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The vehicle's state. World frame NED (x north, y east, z down, origin at the surface),
// body frame x forward, y right, z down, origin at the CG.
struct VehicleState {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  // CG position in NED (z = depth)
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d v_body_m_s = Eigen::Vector3d::Zero();              // (u, v, w)
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();            // (p, q, r)
  // Force each thruster delivers now (N, along its direction); lags the command.
  std::array<double, kMaxThrusters> thrust_n{};

  [[nodiscard]] Vector6d nu() const;
};

// What the water and the world do to the vehicle, as functions of time (and of the state,
// for contact). The model calls them at each RK4 stage, so they must be pure functions of
// their arguments (no hidden state), or the integration is not deterministic.
class Surroundings {
 public:
  virtual ~Surroundings() = default;
  // Water velocity (NED, m/s) at time t_s and its time derivative. Irrotational and uniform
  // over the vehicle. Default: still water.
  virtual void current(double t_s, Eigen::Vector3d* v_world_m_s,
                       Eigen::Vector3d* a_world_m_s2) const;
  // Extra wrench (force, moment about the CG; body frame) acting on the vehicle, e.g. contact
  // with the target. Default: none.
  [[nodiscard]] virtual Vector6d externalWrench(double t_s, const VehicleState& state) const;
};

// Everything the model computes for a state besides the derivative (for sensors and tests).
struct VehicleForces {
  Vector6d thrust = Vector6d::Zero();     // body wrench of the thrusters
  Vector6d restoring = Vector6d::Zero();  // gravity + buoyancy (body)
  Vector6d damping = Vector6d::Zero();    // -D(nu_r) nu_r (body)
  Vector6d external = Vector6d::Zero();   // from Surroundings::externalWrench
  Vector6d nu_dot = Vector6d::Zero();     // body-frame acceleration d(nu)/dt
  double buoyancy_n = 0.0;                // after the surface model
};

// The equations of motion (Fossen 2011, ch. 6-8), with nu_r = nu - nu_c the velocity
// relative to an irrotational current nu_c = (R^T v_c, 0):
//   M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau
// M_RB = diag(m, m, m, Ix, Iy, Iz) (origin at the CG), M_A = diag(added_mass),
// C_RB(nu) nu = [m w x v; w x I w], C_A(nu_r) nu_r = [w x A1 v_r; v_r x A1 v_r + w x A2 w]
// (the Munk moment is the v_r x A1 v_r term), D(nu_r) = diag(lin) + diag(quad) |nu_r|,
// g(eta): weight W = m g at the CG and buoyancy B = rho g V (times the submerged fraction)
// at the centre of buoyancy. tau: the thrusters (tau = allocation * thrust) plus the
// external wrench. nu_r_dot = nu_dot - nu_c_dot with nu_c_dot = (R^T a_c - w x R^T v_c, 0).
// Kinematics: p_dot = R v, q_dot = q (x) (0, w) / 2.
//
// Thrusters follow their first-order lag exactly (exponential, not integrated by RK4), and
// the thrust at each RK4 stage is that exact solution at the stage time.
//
// All methods allocate nothing.
class VehicleModel {
 public:
  // Checks the parameters (validateVehicle, validateEnvironment); errors name the field.
  static Result<VehicleModel> create(const VehicleParams& vehicle, const EnvironmentParams& env);

  [[nodiscard]] int thrusterCount() const { return thruster_count_; }
  [[nodiscard]] const VehicleParams& params() const { return params_; }
  [[nodiscard]] const EnvironmentParams& environment() const { return env_; }
  // Total mass matrix M_RB + M_A.
  [[nodiscard]] const Matrix6d& massMatrix() const { return mass_; }
  // Column i: body wrench (force; moment about the CG) of thruster i at 1 N. The
  // allocation geometry, what a controller needs to allocate its demands.
  [[nodiscard]] Eigen::Matrix<double, 6, Eigen::Dynamic> allocationMatrix() const;
  // Thrust (N) thruster i asks for at command c (clamped to [-1, 1]; NaN asks for 0).
  [[nodiscard]] double thrustForCommand(int i, double command) const;
  // Weight and full buoyancy (N).
  [[nodiscard]] double weightN() const { return weight_n_; }
  [[nodiscard]] double fullBuoyancyN() const { return buoyancy_n_; }
  // Depth of the CG at which a positively buoyant vehicle floats with the thrusters off
  // (surface model), or +inf when the vehicle sinks.
  [[nodiscard]] double floatingDepthM() const;

  // d(nu)/dt and the forces behind it at `state`, time t_s, the thrusters delivering
  // state.thrust_n. Body frame.
  [[nodiscard]] VehicleForces forces(const VehicleState& state, double t_s,
                                     const Surroundings& surroundings) const;

  // Advances `state` from t_s by dt_s (> 0) with one classical RK4 step, the thrusters
  // tracking the forces asked by `commands` (one per thruster, [-1, 1]; extra entries are
  // ignored, missing ones count as 0). The quaternion is renormalised after the step.
  void step(VehicleState* state, double t_s, double dt_s, std::span<const double> commands,
            const Surroundings& surroundings) const;

  // Kinetic energy 0.5 nu^T M nu (relative to still water) and the potential energy of
  // weight and buoyancy (deep water), for conservation checks.
  [[nodiscard]] double kineticEnergyJ(const VehicleState& state) const;
  [[nodiscard]] double potentialEnergyJ(const VehicleState& state) const;

 private:
  struct Derivative {
    Eigen::Vector3d p_dot;
    Eigen::Vector4d q_dot;  // (w, x, y, z)
    Vector6d nu_dot;
  };
  [[nodiscard]] Derivative derivative(const VehicleState& state, double t_s,
                                      const Surroundings& surroundings) const;

  VehicleParams params_;
  EnvironmentParams env_;
  int thruster_count_ = 0;
  Matrix6d mass_ = Matrix6d::Zero();
  Matrix6d mass_inv_ = Matrix6d::Zero();
  Vector6d added_mass_ = Vector6d::Zero();
  Eigen::Matrix<double, 6, kMaxThrusters> allocation_ =
      Eigen::Matrix<double, 6, kMaxThrusters>::Zero();
  double weight_n_ = 0.0;
  double buoyancy_n_ = 0.0;
};

}  // namespace ssl::sim
