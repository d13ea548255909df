// The service's parameters against the simulated vehicle: differences, wiring, exact params.
#include "sim_params.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "config/extrinsics_yaml.hpp"

namespace ssl::auv_homing {
namespace {

// The simulated camera's mount (sim/sim_camera.hpp's convention, which extrinsics_yaml.hpp's
// mount_rpy_deg shares): X_vehicle = T X_cam.
Eigen::Isometry3d simMount(const sim::CameraParams& cam) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(cam.heading_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(cam.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(cam.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix() *
               config::nominalForwardCamera();
  T.translation() = cam.position_m;
  return T;
}

// Column i: thruster i's wrench at full forward thrust, [F d; r x F d].
control::AllocationConfig simAllocation(const std::vector<sim::ThrusterParams>& th) {
  control::AllocationConfig a;
  a.thruster_count = static_cast<int>(th.size());
  a.matrix.setZero();
  for (std::size_t i = 0; i < th.size(); ++i) {
    const Eigen::Vector3d f = th[i].max_forward_n * th[i].direction.normalized();
    a.matrix.col(static_cast<Eigen::Index>(i)).head<3>() = f;
    a.matrix.col(static_cast<Eigen::Index>(i)).tail<3>() = th[i].position_m.cross(f);
  }
  return a;
}

// v with `digits` decimals.
std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool differs(double a, double b, double tol) { return std::abs(a - b) > tol; }

}  // namespace

std::vector<std::string> simDifferences(const ServiceParams& params, const sim::SimConfig& given) {
  const sim::SimConfig sim = sim::asRun(given);
  std::vector<std::string> out;
  const sim::CameraParams& cam = sim.vehicle.camera;
  if (params.camera.model) {
    const geometry::CameraIntrinsics& k = params.camera.model->intrinsics();
    const auto& s = cam.intrinsics;
    const std::pair<const char*, std::pair<double, double>> px[] = {
        {"fx", {k.fx, s.fx}}, {"fy", {k.fy, s.fy}}, {"cx", {k.cx, s.cx}}, {"cy", {k.cy, s.cy}}};
    for (const auto& [name, v] : px) {
      if (differs(v.first, v.second, 1e-6)) {
        out.push_back(std::string("camera.calibration: ") + name + " " + num(v.first, 2) +
                      " px, the simulated camera's " + num(v.second, 2) + " px");
      }
    }
    const std::span<const double> c = params.camera.model->coefficients();
    for (std::size_t i = 0; i < cam.distortion.size(); ++i) {
      const double mine = i < c.size() ? c[i] : 0.0;
      if (differs(mine, cam.distortion[i], 1e-9)) {
        out.push_back("camera.calibration: distortion coefficient " + std::to_string(i) + " " +
                      num(mine, 4) + ", the simulated lens's " + num(cam.distortion[i], 4));
      }
    }
  }
  const Eigen::Isometry3d T_sim = simMount(cam);
  const double angle_deg =
      Eigen::AngleAxisd(params.camera.T_vehicle_cam.linear().transpose() * T_sim.linear()).angle() *
      180.0 / std::numbers::pi;
  if (angle_deg > 0.01) {
    out.push_back("camera.extrinsics: mount " + num(angle_deg, 2) +
                  " deg off the simulated camera's");
  }
  const double shift_m = (params.camera.T_vehicle_cam.translation() - T_sim.translation()).norm();
  if (shift_m > 1e-4) {
    out.push_back("camera.extrinsics: translation_m " + num(shift_m, 3) +
                  " m from the simulated camera's");
  }
  const control::AllocationConfig truth = simAllocation(sim.vehicle.vehicle.thrusters);
  const control::AllocationConfig& a = params.controller.allocation;
  if (a.thruster_count == truth.thruster_count) {
    for (int i = 0; i < a.thruster_count; ++i) {
      const double mine = a.matrix.col(i).head<3>().norm();
      const double real = truth.matrix.col(i).head<3>().norm();
      const double dir_err = (a.matrix.col(i) - truth.matrix.col(i) * (mine / real)).norm();
      if (differs(mine, real, 1e-3 * real)) {
        out.push_back("controller.allocation: thruster " + std::to_string(i) + " " + num(mine, 1) +
                      " N at full forward, the simulated one's " + num(real, 1) + " N");
      } else if (dir_err > 1e-3 * real) {
        out.push_back("controller.allocation: thruster " + std::to_string(i) +
                      "'s direction or position differs (wrench off by " + num(dir_err, 2) +
                      " of " + num(real, 1) + " N)");
      }
    }
  }
  const sim::EnvironmentParams& env = sim.world.environment;
  const config::CanSection& can = params.can;
  if (differs(can.depth.water_density_kg_m3, env.water_density_kg_m3, 1e-6)) {
    out.push_back("can.depth.water_density_kg_m3: " + num(can.depth.water_density_kg_m3, 1) +
                  ", the simulated water's " + num(env.water_density_kg_m3, 1));
  }
  if (differs(can.depth.surface_pressure_pa, env.surface_pressure_pa, 1e-3)) {
    out.push_back("can.depth.surface_pressure_pa: " + num(can.depth.surface_pressure_pa, 0) +
                  ", the simulated surface's " + num(env.surface_pressure_pa, 0));
  }
  if (differs(can.depth.gravity_m_s2, env.gravity_m_s2, 1e-6)) {
    out.push_back("can.depth.gravity_m_s2: " + num(can.depth.gravity_m_s2, 5) +
                  ", the simulated world's " + num(env.gravity_m_s2, 5));
  }
  const sim::SimNodesConfig nodes;
  const double counts_per_volt = 1023.0 / nodes.adc_reference_v;
  if (differs(can.collision_counts_per_volt, counts_per_volt, 1e-3 * counts_per_volt)) {
    out.push_back("can.collision.counts_per_volt: " + num(can.collision_counts_per_volt, 1) +
                  ", the simulated ADC's " + num(counts_per_volt, 1));
  }
  return out;
}

Status checkSimWiring(const ServiceParams& params, const sim::SimConfig& sim,
                      const sim::SimNodesConfig& nodes) {
  const auto check = [](const char* field, int mine, int sim_id) -> Status {
    if (mine != 0 && mine != sim_id) {
      return Error{std::string(field) + ": " + std::to_string(mine) +
                   ", but the simulated node is " + std::to_string(sim_id) +
                   " (the service would hear nothing from it)"};
    }
    return Status::okStatus();
  };
  if (Status s = check("can.imu.node_id", params.can.imu.node_id, nodes.ahrs_node_id); !s) return s;
  if (Status s = check("can.depth.node_id", params.can.depth.node_id, nodes.pressure_node_id); !s) {
    return s;
  }
  if (Status s =
          check("can.collision.node_id", params.can.collision.node_id, nodes.collision_node_id);
      !s) {
    return s;
  }
  const std::size_t n = sim.vehicle.vehicle.thrusters.size();
  if (params.can.thrusters.count != n ||
      params.controller.allocation.thruster_count != static_cast<int>(n)) {
    return Error{"can.thrusters.count " + std::to_string(params.can.thrusters.count) +
                 " / controller.allocation " +
                 std::to_string(params.controller.allocation.thruster_count) +
                 " thrusters, but the simulated vehicle has " + std::to_string(n)};
  }
  return Status::okStatus();
}

Status applySimVehicle(const sim::SimConfig& given, const sim::SimNodesConfig& nodes,
                       ServiceParams& params) {
  const sim::SimConfig sim = sim::asRun(given);
  const sim::CameraParams& cam = sim.vehicle.camera;
  const geometry::CameraIntrinsics in{cam.intrinsics.width, cam.intrinsics.height,
                                      cam.intrinsics.fx,    cam.intrinsics.fy,
                                      cam.intrinsics.cx,    cam.intrinsics.cy};
  const bool lens =
      std::any_of(cam.distortion.begin(), cam.distortion.end(), [](double k) { return k != 0.0; });
  Result<geometry::CameraModel> model = geometry::CameraModel::create(
      in, lens ? geometry::DistortionModel::kPlumbBob : geometry::DistortionModel::kNone,
      lens ? std::span<const double>(cam.distortion) : std::span<const double>());
  if (!model) return model.error().withContext("sim camera");
  params.camera.model.emplace(std::move(model).value());
  params.camera.T_vehicle_cam = simMount(cam);
  params.target = sim.world.target;

  const auto& th = sim.vehicle.vehicle.thrusters;
  if (th.empty() || th.size() > 8) return Error{"sim vehicle: 1..8 thrusters needed"};
  const control::AllocationConfig a = simAllocation(th);
  params.controller.allocation.thruster_count = a.thruster_count;
  params.controller.allocation.matrix = a.matrix;
  params.can.thrusters.count = th.size();
  params.can.imu.node_id = nodes.ahrs_node_id;
  params.can.depth.node_id = nodes.pressure_node_id;
  params.can.depth.water_density_kg_m3 = sim.world.environment.water_density_kg_m3;
  params.can.depth.surface_pressure_pa = sim.world.environment.surface_pressure_pa;
  params.can.depth.gravity_m_s2 = sim.world.environment.gravity_m_s2;
  params.can.collision.node_id = nodes.collision_node_id;
  params.can.collision_counts_per_volt = 1023.0 / nodes.adc_reference_v;
  return Status::okStatus();
}

}  // namespace ssl::auv_homing
