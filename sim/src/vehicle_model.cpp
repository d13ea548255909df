// VehicleModel: Fossen's equations of motion in the body frame, integrated with RK4.
#include "sim/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssl::sim {
namespace {

Eigen::Vector3d cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.cross(b); }

// Fraction of the hull under water for the CG at depth z (surface model, see RigidBodyParams).
double submergedFraction(double z_m, double hull_height_m) {
  return std::clamp(0.5 + z_m / hull_height_m, 0.0, 1.0);
}

}  // namespace

Vector6d VehicleState::nu() const {
  Vector6d n;
  n << v_body_m_s, w_body_rad_s;
  return n;
}

void Surroundings::current(double /*t_s*/, Eigen::Vector3d* v_world_m_s,
                           Eigen::Vector3d* a_world_m_s2) const {
  v_world_m_s->setZero();
  a_world_m_s2->setZero();
}

Vector6d Surroundings::externalWrench(double /*t_s*/, const VehicleState& /*state*/) const {
  return Vector6d::Zero();
}

Result<VehicleModel> VehicleModel::create(const VehicleParams& vehicle,
                                          const EnvironmentParams& env) {
  if (auto e = validateVehicle(vehicle)) return Error{*e};
  if (auto e = validateEnvironment(env)) return Error{*e};
  VehicleModel m;
  m.params_ = vehicle;
  m.env_ = env;
  m.thruster_count_ = static_cast<int>(vehicle.thrusters.size());
  const RigidBodyParams& b = vehicle.body;
  Vector6d rb;
  rb << b.mass_kg, b.mass_kg, b.mass_kg, b.inertia_kg_m2;
  m.added_mass_ = b.added_mass;
  m.mass_ = (rb + b.added_mass).asDiagonal();
  m.mass_inv_ = m.mass_.inverse();
  for (int i = 0; i < m.thruster_count_; ++i) {
    ThrusterParams& t = m.params_.thrusters[static_cast<std::size_t>(i)];
    t.direction.normalize();
    m.allocation_.col(i) << t.direction, t.position_m.cross(t.direction);
  }
  m.weight_n_ = b.mass_kg * env.gravity_m_s2;
  m.buoyancy_n_ = env.water_density_kg_m3 * env.gravity_m_s2 * b.displaced_volume_m3;
  return m;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> VehicleModel::allocationMatrix() const {
  return allocation_.leftCols(thruster_count_);
}

double VehicleModel::thrustForCommand(int i, double command) const {
  if (i < 0 || i >= thruster_count_ || std::isnan(command)) return 0.0;
  const ThrusterParams& t = params_.thrusters[static_cast<std::size_t>(i)];
  const double c = std::clamp(command, -1.0, 1.0);
  return c >= 0.0 ? c * t.max_forward_n : c * t.max_reverse_n;
}

double VehicleModel::floatingDepthM() const {
  if (buoyancy_n_ <= weight_n_) return std::numeric_limits<double>::infinity();
  // B * fraction(z) = W with fraction = 0.5 + z / h.
  return params_.body.hull_height_m * (weight_n_ / buoyancy_n_ - 0.5);
}

VehicleForces VehicleModel::forces(const VehicleState& s, double t_s,
                                   const Surroundings& surroundings) const {
  VehicleForces f;
  const RigidBodyParams& b = params_.body;
  const Eigen::Matrix3d R = s.q_world_body.toRotationMatrix();
  const Eigen::Matrix3d Rt = R.transpose();

  Eigen::Vector3d vc_world;
  Eigen::Vector3d ac_world;
  surroundings.current(t_s, &vc_world, &ac_world);
  const Eigen::Vector3d& v = s.v_body_m_s;
  const Eigen::Vector3d& w = s.w_body_rad_s;
  const Eigen::Vector3d vc_body = Rt * vc_world;
  const Eigen::Vector3d ac_body = Rt * ac_world;  // the water's acceleration, body axes
  const Eigen::Vector3d v_r = v - vc_body;
  // Body-frame derivative of the current's body-frame velocity (what nu_r_dot subtracts).
  const Eigen::Vector3d nuc_dot = ac_body - cross(w, vc_body);

  for (int i = 0; i < thruster_count_; ++i) {
    f.thrust += allocation_.col(i) * s.thrust_n[static_cast<std::size_t>(i)];
  }

  const double fraction = submergedFraction(s.p_world_m.z(), b.hull_height_m);
  f.buoyancy_n = buoyancy_n_ * fraction;
  const Eigen::Vector3d f_gravity = Rt * Eigen::Vector3d(0.0, 0.0, weight_n_);
  const Eigen::Vector3d f_buoyancy = Rt * Eigen::Vector3d(0.0, 0.0, -f.buoyancy_n);
  f.restoring << f_gravity + f_buoyancy, cross(b.centre_of_buoyancy_m, f_buoyancy);

  Vector6d nu_r;
  nu_r << v_r, w;
  f.damping = -(b.linear_damping.cwiseProduct(nu_r) +
                b.quadratic_damping.cwiseProduct(nu_r.cwiseAbs()).cwiseProduct(nu_r));

  f.external = surroundings.externalWrench(t_s, s);

  Vector6d coriolis;
  const Eigen::Vector3d a1_vr = added_mass_.head<3>().cwiseProduct(v_r);
  const Eigen::Vector3d a2_w = added_mass_.tail<3>().cwiseProduct(w);
  coriolis << b.mass_kg * cross(w, v) + cross(w, a1_vr),
      cross(w, b.inertia_kg_m2.cwiseProduct(w)) + cross(v_r, a1_vr) + cross(w, a2_w);

  // The water's acceleration acts through the added mass (M_A nu_c_dot, from nu_r_dot) and,
  // on the displaced water, through the pressure gradient (Froude-Krylov, rho V fraction
  // times the inertial acceleration of the water): a neutrally buoyant body then follows an
  // accelerating current exactly.
  Vector6d fluid = Vector6d::Zero();
  fluid.head<3>() = added_mass_.head<3>().cwiseProduct(nuc_dot) +
                    (env_.water_density_kg_m3 * b.displaced_volume_m3 * fraction) * ac_body;

  f.nu_dot = mass_inv_ * (f.thrust + f.external + f.restoring + f.damping - coriolis + fluid);
  return f;
}

VehicleModel::Derivative VehicleModel::derivative(const VehicleState& s, double t_s,
                                                  const Surroundings& surroundings) const {
  Derivative d;
  d.p_dot = s.q_world_body * s.v_body_m_s;
  const Eigen::Quaterniond omega(0.0, s.w_body_rad_s.x(), s.w_body_rad_s.y(), s.w_body_rad_s.z());
  d.q_dot = 0.5 * (s.q_world_body * omega).coeffs();
  d.nu_dot = forces(s, t_s, surroundings).nu_dot;
  return d;
}

void VehicleModel::step(VehicleState* state, double t_s, double dt_s,
                        std::span<const double> commands, const Surroundings& surroundings) const {
  if (!(dt_s > 0.0)) return;
  // Exact first-order thruster response at the stage times 0, dt/2 and dt.
  std::array<double, kMaxThrusters> asked{};
  std::array<double, kMaxThrusters> at_half{};
  std::array<double, kMaxThrusters> at_end{};
  for (int i = 0; i < thruster_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    asked[k] = thrustForCommand(i, k < commands.size() ? commands[k] : 0.0);
    const double tau = params_.thrusters[k].time_constant_s;
    const double f0 = state->thrust_n[k];
    const double e_half = tau > 0.0 ? std::exp(-0.5 * dt_s / tau) : 0.0;
    at_half[k] = asked[k] + (f0 - asked[k]) * e_half;
    at_end[k] = asked[k] + (f0 - asked[k]) * e_half * e_half;
  }

  const VehicleState s0 = *state;
  const auto stage = [&](const Derivative& d, double h,
                         const std::array<double, kMaxThrusters>& thrust) {
    VehicleState s = s0;
    s.p_world_m += h * d.p_dot;
    s.q_world_body.coeffs() += h * d.q_dot;
    s.q_world_body.normalize();
    s.v_body_m_s += h * d.nu_dot.head<3>();
    s.w_body_rad_s += h * d.nu_dot.tail<3>();
    s.thrust_n = thrust;
    return s;
  };

  const Derivative k1 = derivative(s0, t_s, surroundings);
  const Derivative k2 = derivative(stage(k1, 0.5 * dt_s, at_half), t_s + 0.5 * dt_s, surroundings);
  const Derivative k3 = derivative(stage(k2, 0.5 * dt_s, at_half), t_s + 0.5 * dt_s, surroundings);
  const Derivative k4 = derivative(stage(k3, dt_s, at_end), t_s + dt_s, surroundings);

  const double w6 = dt_s / 6.0;
  state->p_world_m += w6 * (k1.p_dot + 2.0 * k2.p_dot + 2.0 * k3.p_dot + k4.p_dot);
  state->q_world_body.coeffs() += w6 * (k1.q_dot + 2.0 * k2.q_dot + 2.0 * k3.q_dot + k4.q_dot);
  state->q_world_body.normalize();
  const Vector6d dnu = w6 * (k1.nu_dot + 2.0 * k2.nu_dot + 2.0 * k3.nu_dot + k4.nu_dot);
  state->v_body_m_s += dnu.head<3>();
  state->w_body_rad_s += dnu.tail<3>();
  state->thrust_n = at_end;
}

double VehicleModel::kineticEnergyJ(const VehicleState& s) const {
  const Vector6d n = s.nu();
  return 0.5 * n.dot(mass_ * n);
}

double VehicleModel::potentialEnergyJ(const VehicleState& s) const {
  // U = -W z_cg + B z_cb (z down): zero for the CG at the surface, upright.
  const Eigen::Vector3d cb_world = s.q_world_body * params_.body.centre_of_buoyancy_m;
  return (buoyancy_n_ - weight_n_) * s.p_world_m.z() + buoyancy_n_ * cb_world.z();
}

}  // namespace ssl::sim
