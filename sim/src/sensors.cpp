// The simulated IMU, depth and collision sensors.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/collision_sensor.hpp"
#include "sim/depth_sensor.hpp"
#include "sim/imu_sensor.hpp"

namespace ssl::sim {
namespace {

std::optional<std::string> rate(double hz) {
  if (!(hz > 0.0) || !std::isfinite(hz) || hz > 10000.0) {
    std::ostringstream s;
    s << "rate_hz: must be in (0, 10000], got " << hz;
    return s.str();
  }
  return std::nullopt;
}

// First of the named values that is negative or not finite, as "name: must be >= 0".
std::optional<std::string> nonNegative(std::initializer_list<std::pair<const char*, double>> v) {
  for (const auto& [name, x] : v) {
    if (!(x >= 0.0) || !std::isfinite(x)) {
      std::ostringstream s;
      s << name << ": must be >= 0, got " << x;
      return s.str();
    }
  }
  return std::nullopt;
}

Eigen::Vector3d gaussian3(Rng& rng, double sigma) {
  const double x = rng.gaussian();
  const double y = rng.gaussian();
  const double z = rng.gaussian();
  return sigma * Eigen::Vector3d(x, y, z);
}

}  // namespace

std::optional<std::string> validateImu(const ImuParams& p) {
  if (auto e = rate(p.rate_hz)) return e;
  if (!p.gyro_bias_rad_s.allFinite()) return "gyro_bias_rad_s: must be finite";
  return nonNegative({{"attitude_noise_rad", p.attitude_noise_rad},
                      {"heading_noise_rad", p.heading_noise_rad},
                      {"heading_bias_sigma_rad", p.heading_bias_sigma_rad},
                      {"gyro_noise_rad_s", p.gyro_noise_rad_s},
                      {"gyro_bias_sigma_rad_s", p.gyro_bias_sigma_rad_s},
                      {"gyro_bias_walk_rad_s_sqrt_s", p.gyro_bias_walk_rad_s_sqrt_s},
                      {"accel_noise_m_s2", p.accel_noise_m_s2},
                      {"accel_bias_sigma_m_s2", p.accel_bias_sigma_m_s2}});
}

std::optional<std::string> validateDepth(const DepthParams& p) {
  if (auto e = rate(p.rate_hz)) return e;
  if (!p.position_m.allFinite()) return "position_m: must be finite";
  return nonNegative({{"noise_pa", p.noise_pa}, {"resolution_pa", p.resolution_pa}});
}

std::optional<std::string> validateCollision(const CollisionParams& p) {
  if (auto e = rate(p.rate_hz)) return e;
  if (auto e = nonNegative({{"baseline_adc", p.baseline_adc},
                            {"noise_adc", p.noise_adc},
                            {"bumper_stiffness_n_m", p.bumper_stiffness_n_m},
                            {"hull_stiffness_n_m", p.hull_stiffness_n_m},
                            {"contact_damping_n_s_m", p.contact_damping_n_s_m},
                            {"board_margin_m", p.board_margin_m}})) {
    return e;
  }
  if (!(p.full_scale_adc > p.baseline_adc) || p.full_scale_adc > 65535.0) {
    return "full_scale_adc: must be in (baseline_adc, 65535]";
  }
  if (!(p.travel_m > 0.0) || !std::isfinite(p.travel_m)) return "travel_m: must be > 0";
  return std::nullopt;
}

// --- IMU ---

ImuSensor::ImuSensor(const ImuParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  gyro_bias_rad_s_ = params.gyro_bias_rad_s + gaussian3(rng_, params.gyro_bias_sigma_rad_s);
  accel_bias_m_s2_ = gaussian3(rng_, params.accel_bias_sigma_m_s2);
  heading_bias_rad_ = params.heading_bias_sigma_rad * rng_.gaussian();
}

ImuSample ImuSensor::sample(std::int64_t t_ns, const VehicleState& state, const Vector6d& nu_dot,
                            double gravity_m_s2) {
  if (last_t_ns_ && t_ns > *last_t_ns_) {
    const double dt_s = static_cast<double>(t_ns - *last_t_ns_) * 1e-9;
    gyro_bias_rad_s_ += gaussian3(rng_, params_.gyro_bias_walk_rad_s_sqrt_s * std::sqrt(dt_s));
  }
  last_t_ns_ = t_ns;

  ImuSample s;
  s.t_sample_ns = t_ns;
  // Heading error about the world's down axis, roll/pitch error about the body's own axes.
  const double heading_err = heading_bias_rad_ + params_.heading_noise_rad * rng_.gaussian();
  const double roll_err = params_.attitude_noise_rad * rng_.gaussian();
  const double pitch_err = params_.attitude_noise_rad * rng_.gaussian();
  s.q_world_body = (Eigen::AngleAxisd(heading_err, Eigen::Vector3d::UnitZ()) * state.q_world_body *
                    Eigen::AngleAxisd(roll_err, Eigen::Vector3d::UnitX()) *
                    Eigen::AngleAxisd(pitch_err, Eigen::Vector3d::UnitY()))
                       .normalized();
  s.gyro_rad_s = state.w_body_rad_s + gyro_bias_rad_s_ + gaussian3(rng_, params_.gyro_noise_rad_s);
  // Specific force: the acceleration of the CG in an inertial frame (body-frame derivative
  // plus the transport term w x v) minus gravity, in body axes.
  const Eigen::Vector3d a_body = nu_dot.head<3>() + state.w_body_rad_s.cross(state.v_body_m_s);
  const Eigen::Vector3d g_body =
      state.q_world_body.conjugate() * Eigen::Vector3d(0.0, 0.0, gravity_m_s2);
  s.accel_m_s2 = a_body - g_body + accel_bias_m_s2_ + gaussian3(rng_, params_.accel_noise_m_s2);
  return s;
}

// --- Depth ---

DepthSensor::DepthSensor(const DepthParams& params, const EnvironmentParams& env,
                         std::uint64_t seed)
    : params_(params), env_(env), rng_(seed) {}

DepthSample DepthSensor::sample(std::int64_t t_ns, const VehicleState& state) {
  const double z_m = state.p_world_m.z() + (state.q_world_body * params_.position_m).z();
  const double rho_g = env_.water_density_kg_m3 * env_.gravity_m_s2;
  double p =
      env_.surface_pressure_pa + rho_g * std::max(z_m, 0.0) + params_.noise_pa * rng_.gaussian();
  if (params_.resolution_pa > 0.0)
    p = params_.resolution_pa * std::round(p / params_.resolution_pa);
  DepthSample s;
  s.t_sample_ns = t_ns;
  s.pressure_pa = p;
  s.depth_m = (p - env_.surface_pressure_pa) / rho_g;
  return s;
}

// --- Collision ---

NoseContact noseContact(const VehicleState& state, const Eigen::Vector3d& nose_body_m,
                        const Eigen::Isometry3d& T_world_target, const BoardExtent& board,
                        const CollisionParams& params) {
  NoseContact c;
  const Eigen::Vector3d nose_world = state.p_world_m + state.q_world_body * nose_body_m;
  const Eigen::Vector3d nose_target = T_world_target.inverse() * nose_world;
  c.distance_m = -nose_target.z();
  c.over_board = nose_target.x() >= board.x0_m && nose_target.x() <= board.x1_m &&
                 nose_target.y() >= board.y0_m && nose_target.y() <= board.y1_m &&
                 c.distance_m > -0.2;
  if (!c.over_board) return c;
  c.compression_m = std::clamp(params.travel_m - c.distance_m, 0.0, params.travel_m);
  if (c.compression_m <= 0.0) return c;

  // Into-the-board axis (target z) in world; speed of the nose along it (target at rest).
  const Eigen::Vector3d n_world = T_world_target.linear().col(2);
  const Eigen::Vector3d nose_v_world =
      state.q_world_body * (state.v_body_m_s + state.w_body_rad_s.cross(nose_body_m));
  const double approach_m_s = nose_v_world.dot(n_world);
  double force_n = params.bumper_stiffness_n_m * c.compression_m +
                   params.hull_stiffness_n_m * std::max(-c.distance_m, 0.0) +
                   params.contact_damping_n_s_m * approach_m_s;
  force_n = std::max(force_n, 0.0);
  const Eigen::Vector3d f_body = state.q_world_body.conjugate() * (-force_n * n_world);
  c.wrench_body << f_body, nose_body_m.cross(f_body);
  return c;
}

CollisionSensor::CollisionSensor(const CollisionParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {}

CollisionSample CollisionSensor::sample(std::int64_t t_ns, double compression_m) {
  const double fraction = std::clamp(compression_m / params_.travel_m, 0.0, 1.0);
  const double adc = params_.baseline_adc +
                     (params_.full_scale_adc - params_.baseline_adc) * fraction +
                     params_.noise_adc * rng_.gaussian();
  CollisionSample s;
  s.t_sample_ns = t_ns;
  s.adc = static_cast<std::uint16_t>(std::lround(std::clamp(adc, 0.0, params_.full_scale_adc)));
  return s;
}

}  // namespace ssl::sim
