// ServiceParams from the simulator's vehicle and world configuration.
#include "sim_params.hpp"

#include <Eigen/Geometry>

#include "config/extrinsics_yaml.hpp"

namespace ssl::auv_homing {

Status applySimVehicle(const sim::SimConfig& sim, const sim::SimNodesConfig& nodes,
                       ServiceParams& params) {
  const sim::CameraParams& cam = sim.vehicle.camera;
  const geometry::CameraIntrinsics in{cam.intrinsics.width, cam.intrinsics.height,
                                      cam.intrinsics.fx,    cam.intrinsics.fy,
                                      cam.intrinsics.cx,    cam.intrinsics.cy};
  Result<geometry::CameraModel> model =
      geometry::CameraModel::create(in, geometry::DistortionModel::kNone, {});
  if (!model) return model.error().withContext("sim camera");
  params.camera.model.emplace(std::move(model).value());
  // The same mounting convention as the configuration's extrinsics (extrinsics_yaml.hpp).
  params.camera.T_vehicle_cam.setIdentity();
  params.camera.T_vehicle_cam.linear() =
      (Eigen::AngleAxisd(cam.heading_rad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(cam.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(cam.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix() *
      config::nominalForwardCamera();
  params.camera.T_vehicle_cam.translation() = cam.position_m;
  params.target = sim.world.target;

  const auto& th = sim.vehicle.vehicle.thrusters;
  if (th.empty() || th.size() > 8) return Error{"sim vehicle: 1..8 thrusters needed"};
  control::AllocationConfig& a = params.controller.allocation;
  a.thruster_count = static_cast<int>(th.size());
  a.matrix.setZero();
  for (std::size_t i = 0; i < th.size(); ++i) {
    const Eigen::Vector3d f = th[i].max_forward_n * th[i].direction.normalized();
    a.matrix.col(static_cast<Eigen::Index>(i)).head<3>() = f;
    a.matrix.col(static_cast<Eigen::Index>(i)).tail<3>() = th[i].position_m.cross(f);
  }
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
